// A shared library that is not a model plugin: it has no escape_model_plugin_v1.
extern "C" int escape_test_not_a_model() {
  return 42;
}
