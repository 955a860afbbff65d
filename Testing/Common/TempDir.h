#pragma once
// Test helpers shared by the Common and IO tests: a fresh folder per test under the build tree
// (removed afterwards), whole-file reading and stdout/stderr capture.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace pssm::test {

class TempDir {
public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "test";
    for (auto& c : name)
      if (c == '/') c = '_';
    path_ = std::filesystem::path(PSSM_BINARY_DIR) / "Testing" / "tmp" / (name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string path() const { return path_.string(); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Names of the entries in the folder (sorted), hidden ones included.
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(file(name), std::ios::binary) << content;
    return file(name);
  }

private:
  std::filesystem::path path_;
};

inline std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Redirects a standard stream's file descriptor (stdout or stderr) into a file for the lifetime
/// of the object; finish() restores it and returns what was written. The file is not a terminal.
class OutputCapture {
public:
  OutputCapture(std::FILE* stream, std::string path) : stream_(stream), path_(std::move(path)) {
    std::fflush(stream_);
    std::cout.flush();
    std::cerr.flush();
    saved_ = ::dup(fileno(stream_));
    std::FILE* f = std::fopen(path_.c_str(), "w");
    ::dup2(fileno(f), fileno(stream_));
    std::fclose(f);
  }
  ~OutputCapture() {
    if (saved_ >= 0) finish();
  }
  OutputCapture(const OutputCapture&) = delete;
  OutputCapture& operator=(const OutputCapture&) = delete;
  std::string finish() {
    std::fflush(stream_);
    std::cout.flush();
    std::cerr.flush();
    ::dup2(saved_, fileno(stream_));
    ::close(saved_);
    saved_ = -1;
    return readAll(path_);
  }

private:
  std::FILE* stream_;
  std::string path_;
  int saved_ = -1;
};

}  // namespace pssm::test
