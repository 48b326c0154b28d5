#pragma once
// What the CLI tests share: a scratch folder per test, reading files whole, and running a
// shell command with its stdout and stderr captured. Header-only (the CLI tests do not link
// the support library).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace flowarrest::testing {

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

inline int count_lines(const std::string& s) {
    int n = 0;
    for (char c : s)
        n += c == '\n';
    return n;
}

struct CommandResult {
    int code; // exit code, or 128 + signal
    std::string out, err;
};

// Runs `command` through the shell with stdout and stderr captured in files of `dir` (and
// stdin from `stdin_text` when given).
inline CommandResult run_shell(const std::string& command, const std::filesystem::path& dir,
                               const std::string* stdin_text = nullptr) {
    std::string line = command;
    if (stdin_text) {
        std::ofstream(dir / "stdin", std::ios::binary) << *stdin_text;
        line += " < " + (dir / "stdin").string();
    }
    line += " > " + (dir / "out").string() + " 2> " + (dir / "err").string();
    const int status = std::system(line.c_str());
    int code = -1;
    if (WIFEXITED(status))
        code = WEXITSTATUS(status);
    else if (WIFSIGNALED(status))
        code = 128 + WTERMSIG(status);
    return {code, slurp(dir / "out"), slurp(dir / "err")};
}

// A fixture with an empty folder per test (flowarrest_<suite>_<test> under the temporary
// directory), removed afterwards unless KEEP_CLI_TEST_FILES is set.
class ScratchDirTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = std::filesystem::temp_directory_path() /
               (std::string("flowarrest_") + info->test_suite_name() + "_" + info->name());
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override {
        if (!std::getenv("KEEP_CLI_TEST_FILES"))
            std::filesystem::remove_all(dir_);
    }
    // Writes `bytes` to a file of the scratch folder and returns its path.
    std::filesystem::path file(const std::string& name, const std::string& bytes) {
        std::ofstream(dir_ / name, std::ios::binary) << bytes;
        return dir_ / name;
    }
    std::filesystem::path dir_;
};

} // namespace flowarrest::testing
