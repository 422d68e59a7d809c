// Reading a spec from a string in unit tests, with every error in the failure message.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "spec/spec_yaml.h"

namespace vs::spec::test {

// Every error of `r`, one "file:line:column: path: message" per line.
inline std::string all_errors(const ParseResult& r) {
  std::string s;
  for (const SpecError& e : r.errors) s += e.str() + "\n";
  return s;
}

// The spec `text` (named t.yaml), which must have no error.
inline Spec parse_ok(const std::string& text) {
  const ParseResult r = parse_spec_string(text, "t.yaml");
  EXPECT_TRUE(r.spec && r.errors.empty()) << all_errors(r);
  return r.spec ? *r.spec : Spec{};
}

// The one error of `text` with the overrides `sets`, as "t.yaml:line:col: path: message
// (expected ...)".
inline std::string one_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  const ParseResult r = parse_spec_string(text, "t.yaml", sets);
  EXPECT_EQ(r.errors.size(), 1u) << all_errors(r);
  EXPECT_FALSE(r.spec);
  return r.errors.empty() ? "" : r.errors[0].str();
}

}  // namespace vs::spec::test
