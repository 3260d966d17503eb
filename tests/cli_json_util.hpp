// tests/cli_json_util.hpp: `jointdyn ARGS --format json` that must succeed, parsed (the CLI tests
// that read a command's JSON; an empty object, with the failure recorded, when it exits non-zero).
#pragma once
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.hpp"

namespace jointdyn::test {

inline nlohmann::json run_json(const std::string& args) {
  const RunResult r = run_jointdyn(args + " --format json");
  EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

}  // namespace jointdyn::test
