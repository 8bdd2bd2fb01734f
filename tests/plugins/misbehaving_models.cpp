// The models of misbehaving_models.hpp as a plugin, for the command-line tests.
#include "misbehaving_models.hpp"

ESCAPE_REGISTER_MODEL(escape::test_models::NanAtSaddle);
ESCAPE_REGISTER_MODEL(escape::test_models::NanAway);
ESCAPE_REGISTER_MODEL(escape::test_models::Throwing);
ESCAPE_REGISTER_MODEL(escape::test_models::Cone);
