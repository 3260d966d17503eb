// fuzz/fuzz_files.hpp: the readers take paths, so a fuzz input is written to files in one private
// folder per process; an input of several files is split at "\n--- NAME\n" lines (NAME the file's
// name in the folder, e.g. "--- arm.urdf"). InputError naming one of the files is the expected
// outcome for bad input; anything else escaping is a bug (abort: libFuzzer reports it).
#pragma once
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace jointdyn::fuzz {

inline const std::string& work_dir() {
  static const std::string d = [] {
    char tmpl[] = "/tmp/jointdyn_fuzz_XXXXXX";
    const char* p = ::mkdtemp(tmpl);
    if (!p) std::abort();
    return std::string(p);
  }();
  return d;
}

inline void write_file(const std::string& path, const std::string& text) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
}

//! The input's files: the text before the first "--- NAME" line goes to `first`, each section to
//! its NAME (a plain file name: no '/' or NUL, not empty, not "." or ".."; other lines stay text).
inline std::vector<std::pair<std::string, std::string>> split_files(const std::string& input, const std::string& first) {
  std::vector<std::pair<std::string, std::string>> files{{first, ""}};
  size_t pos = 0;
  while (pos <= input.size()) {
    size_t end = input.find('\n', pos);
    if (end == std::string::npos) end = input.size();
    const std::string line = input.substr(pos, end - pos);
    const std::string name = line.rfind("--- ", 0) == 0 ? line.substr(4) : "";
    // A plain name: no '/' and no NUL (a path ends at its first NUL: "a\0b" would name the folder).
    if (!name.empty() && name.size() < 64 && name.find('/') == std::string::npos &&
        name.find('\0') == std::string::npos && name != "." && name != "..") {
      files.emplace_back(name, "");
    } else {
      files.back().second += line;
      if (end < input.size()) files.back().second += "\n";
    }
    pos = end + 1;
  }
  return files;
}

//! Write the input's files into work_dir() (removing the previous input's) and return the path of
//! `first`.
inline std::string write_input(const uint8_t* data, size_t size, const std::string& first,
                               std::vector<std::string>* written) {
  for (const auto& p : *written) ::unlink(p.c_str());
  written->clear();
  const std::string input(reinterpret_cast<const char*>(data), size);
  for (const auto& [name, text] : split_files(input, first)) {
    written->push_back(work_dir() + "/" + name);
    write_file(written->back(), text);
  }
  return work_dir() + "/" + first;
}

//! abort() unless the message starts with the work folder (it names a file of the input).
inline void expect_named(const InputError& e) {
  if (std::string(e.what()).rfind(work_dir(), 0) != 0) std::abort();
}

}  // namespace jointdyn::fuzz
