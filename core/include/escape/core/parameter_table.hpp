#pragma once
// ParameterTable<P>: a model's parameters declared once, bound to the members of its plain
// Parameters struct P. Each entry gives the name, unit, description and allowed range (or
// choices); the default is the member's own initializer in P. From the table the library
// derives everything else: the specs listed by `escape models`, the parsing and checking
// of `--set name=value`, the typed P built from resolved values, its validation, and the
// values written to a study's meta.json.
//
//   struct Parameters { double c = 0.0; Drag drag = Drag::kNone; };
//   ParameterTable<Parameters> t;
//   t.real("c", &Parameters::c, "1/s", "linear damping coefficient").at_least(0);
//   t.choice("drag", &Parameters::drag, {{"none", Drag::kNone}, {"linear", Drag::kLinear}},
//            "kind of drag");
//   t.preset("preset", "named parameter sets", {{"custom", {}}, {"earth-moon", {{"c", 0.1}}}});

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "escape/core/parameters.hpp"

namespace escape {

template <class P>
class ParameterTable {
 public:
  // The range of the real parameter just added, set by chaining:
  //   t.real("mu", &P::mu, "1", "mass parameter").greater_than(0).at_most(0.5);
  class RealEntry {
   public:
    RealEntry(ParameterTable& table, std::size_t index) : table_(table), index_(index) {}
    RealEntry& greater_than(double bound) { return lower(bound, false); }
    RealEntry& at_least(double bound) { return lower(bound, true); }
    RealEntry& less_than(double bound) { return upper(bound, false); }
    RealEntry& at_most(double bound) { return upper(bound, true); }
    // Why the range is what it is; quoted in the error message.
    RealEntry& because(std::string reason) {
      range().reason = std::move(reason);
      return *this;
    }

   private:
    ParameterRange& range() { return table_.specs_[index_].range; }
    RealEntry& lower(double bound, bool inclusive) {
      range().lower = bound;
      range().lower_inclusive = inclusive;
      table_.check_default(index_);
      return *this;
    }
    RealEntry& upper(double bound, bool inclusive) {
      range().upper = bound;
      range().upper_inclusive = inclusive;
      table_.check_default(index_);
      return *this;
    }
    ParameterTable& table_;
    std::size_t index_;
  };

  RealEntry real(std::string name, double P::*member, std::string unit, std::string description) {
    ParameterSpec spec;
    spec.name = std::move(name);
    spec.default_value = P{}.*member;
    spec.unit = std::move(unit);
    spec.description = std::move(description);
    add(std::move(spec),
        {[member](P& p, const ParameterValue& v) { p.*member = std::get<double>(v); },
         [member](const P& p) { return ParameterValue(p.*member); }});
    return RealEntry(*this, specs_.size() - 1);
  }

  // An enumerated parameter stored as any value type E (usually an enum class); the
  // default is the choice whose value equals P{}.*member.
  template <class E>
  void choice(std::string name, E P::*member, std::vector<std::pair<std::string, E>> choices,
              std::string description) {
    ParameterSpec spec;
    spec.name = std::move(name);
    spec.description = std::move(description);
    for (const auto& choice : choices) spec.choices.push_back(choice.first);
    auto name_of = [choices, spec_name = spec.name](const E& value) -> std::string {
      for (const auto& choice : choices) {
        if (choice.second == value) return choice.first;
      }
      throw std::logic_error("parameter '" + spec_name + "': its value is none of its choices");
    };
    spec.default_value = name_of(P{}.*member);
    add(std::move(spec),
        {[member, choices](P& p, const ParameterValue& v) {
           for (const auto& choice : choices) {
             if (choice.first == std::get<std::string>(v)) p.*member = choice.second;
           }
         },
         [member, name_of](const P& p) { return ParameterValue(name_of(p.*member)); }});
  }

  // A choice that sets other (real) parameters, with no member of its own; the first
  // preset is the default. An explicit value that contradicts the chosen preset is an
  // error (resolve_parameters).
  void preset(std::string name, std::string description, std::vector<ParameterPreset> presets) {
    if (presets.empty()) throw std::logic_error("preset '" + name + "' has no choices");
    ParameterSpec spec;
    spec.name = std::move(name);
    spec.description = std::move(description);
    spec.default_value = presets.front().choice;
    for (const ParameterPreset& preset : presets) spec.choices.push_back(preset.choice);
    spec.presets = std::move(presets);
    add(std::move(spec), {});
  }

  const std::vector<ParameterSpec>& specs() const { return specs_; }

  // The typed parameters from resolved values (every real checked against its range).
  P from(std::string_view model_name, const ParameterValues& values) const {
    P p{};
    for (std::size_t i = 0; i < specs_.size(); ++i) {
      if (!bindings_[i].set) continue;  // a preset: its values are already in `values`
      const ParameterSpec& spec = specs_[i];
      if (spec.is_choice()) {
        bindings_[i].set(p, values.choice(spec.name));
      } else {
        const double value = values.real(spec.name);
        check_parameter(model_name, spec, value);
        bindings_[i].set(p, value);
      }
    }
    return p;
  }

  // The values of p, in table order (a preset: its default, the choice that sets nothing
  // being unknowable from p).
  ParameterValues values(const P& p) const {
    std::vector<std::pair<std::string, ParameterValue>> out;
    for (std::size_t i = 0; i < specs_.size(); ++i) {
      out.emplace_back(specs_[i].name,
                       bindings_[i].get ? bindings_[i].get(p) : specs_[i].default_value);
    }
    return ParameterValues(std::move(out));
  }

  // Throws std::invalid_argument naming the first real parameter of p out of its range.
  void validate(std::string_view model_name, const P& p) const {
    for (std::size_t i = 0; i < specs_.size(); ++i) {
      if (bindings_[i].get && !specs_[i].is_choice()) {
        check_parameter(model_name, specs_[i], std::get<double>(bindings_[i].get(p)));
      }
    }
  }

 private:
  struct Binding {
    std::function<void(P&, const ParameterValue&)> set;
    std::function<ParameterValue(const P&)> get;
  };

  void add(ParameterSpec spec, Binding binding) {
    for (const ParameterSpec& s : specs_) {
      if (s.name == spec.name)
        throw std::logic_error("parameter '" + spec.name + "' declared twice");
    }
    specs_.push_back(std::move(spec));
    bindings_.push_back(std::move(binding));
  }

  // A default outside its own range is a mistake in the table, found when it is declared.
  void check_default(std::size_t index) const {
    const ParameterSpec& spec = specs_[index];
    if (!spec.range.contains(std::get<double>(spec.default_value))) {
      throw std::logic_error("parameter '" + spec.name + "': its default " +
                             to_string(spec.default_value) + " is outside its range " +
                             spec.range.text());
    }
  }

  std::vector<ParameterSpec> specs_;
  std::vector<Binding> bindings_;
};

}  // namespace escape
