// jointdyn/io/writers/output.cpp
#include "io/writers/output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace jointdyn::io {

namespace {

//! The mode open(path, O_CREAT, 0666) would give a new file (mkstemp makes 0600).
mode_t default_file_mode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return static_cast<mode_t>(0666 & ~mask);
}

bool write_all(int fd, const std::string& content) {
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

OutputSet::~OutputSet() { discard(); }

void OutputSet::stage(const std::string& path, const std::string& content) {
  if (path.empty()) throw InputError("", "empty output file name");
  for (const auto& s : staged_)
    if (s.path == path) throw InputError(path, "given twice as an output of this run");
  std::string tmpl = path + ".tmpXXXXXX";
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw InputError(path, "cannot write output file (does the folder exist and is it writable?)");
  staged_.push_back({path, tmpl, SignalCleanup::remove_path(tmpl), nullptr});  // from here on, discard() removes it
  try {
    staged_.back().lock = std::make_unique<OutputLock>(path);
  } catch (...) {
    ::close(fd);
    ::unlink(tmpl.c_str());
    staged_.pop_back();
    throw;
  }
  const bool ok = ::fchmod(fd, default_file_mode()) == 0 && write_all(fd, content);
  const bool closed = ::close(fd) == 0;
  if (!ok || !closed) {
    ::unlink(tmpl.c_str());
    staged_.pop_back();
    throw InputError(path, "writing the output file failed (disk full?)");
  }
}

void OutputSet::stage_file(const std::string& path, const std::string& source) {
  std::ifstream in(source, std::ios::binary);
  if (!in.is_open()) throw InputError(source, "cannot read the file to be written as " + path);
  std::ostringstream ss;
  if (in.peek() != std::ifstream::traits_type::eof()) ss << in.rdbuf();
  if (in.bad()) throw InputError(source, "cannot read the file to be written as " + path);
  stage(path, ss.str());
}

void OutputSet::commit() {
  for (size_t i = 0; i < staged_.size(); ++i) {
    if (std::rename(staged_[i].temp.c_str(), staged_[i].path.c_str()) != 0) {
      const std::string failed = staged_[i].path;
      std::string done;
      for (size_t k = 0; k < i; ++k) done += (done.empty() ? "" : ", ") + staged_[k].path;
      staged_.erase(staged_.begin(), staged_.begin() + static_cast<std::ptrdiff_t>(i));
      discard();
      throw InputError(failed, "cannot move the finished output into place" +
                                   (done.empty() ? std::string() : " (already written: " + done + ")"));
    }
  }
  staged_.clear();
}

void OutputSet::discard() {
  for (const auto& s : staged_) ::unlink(s.temp.c_str());
  staged_.clear();
}

std::vector<std::string> OutputSet::paths() const {
  std::vector<std::string> p;
  for (const auto& s : staged_) p.push_back(s.path);
  return p;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  OutputSet out;
  out.stage(path, content);
  out.commit();
}

std::string escape_invalid_utf8(const std::string& s) {
  auto cont = [&](size_t k) { return k < s.size() && (static_cast<unsigned char>(s[k]) & 0xC0) == 0x80; };
  std::string out;
  out.reserve(s.size());
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    size_t len = 0;  // length of a valid sequence starting here, 0 if none (RFC 3629 table 3)
    if (c < 0x80) len = 1;
    else if (c >= 0xC2 && c <= 0xDF && cont(i + 1)) len = 2;
    else if (c >= 0xE0 && c <= 0xEF && cont(i + 1) && cont(i + 2)) {
      const unsigned char c1 = static_cast<unsigned char>(s[i + 1]);
      if (!(c == 0xE0 && c1 < 0xA0) && !(c == 0xED && c1 > 0x9F)) len = 3;  // overlong; surrogates
    } else if (c >= 0xF0 && c <= 0xF4 && cont(i + 1) && cont(i + 2) && cont(i + 3)) {
      const unsigned char c1 = static_cast<unsigned char>(s[i + 1]);
      if (!(c == 0xF0 && c1 < 0x90) && !(c == 0xF4 && c1 > 0x8F)) len = 4;  // overlong; > U+10FFFF
    }
    if (len == 0) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
      ++i;
    } else {
      out.append(s, i, len);
      i += len;
    }
  }
  return out;
}

namespace {
Json escaped_copy(const Json& j) {
  if (j.is_string()) return escape_invalid_utf8(j.get_ref<const std::string&>());
  if (j.is_array()) {
    Json a = Json::array();
    for (const auto& e : j) a.push_back(escaped_copy(e));
    return a;
  }
  if (j.is_object()) {
    Json o = Json::object();
    for (const auto& [k, v] : j.items()) o[escape_invalid_utf8(k)] = escaped_copy(v);
    return o;
  }
  return j;
}
}  // namespace

std::string dump_json(const Json& j, int indent) {
  try {
    return j.dump(indent);
  } catch (const Json::type_error& e) {
    if (e.id != 316) throw;  // 316: a string that is not UTF-8
    return escaped_copy(j).dump(indent);
  }
}

Json json_number(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

std::string format_table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> w;
  for (const auto& r : rows)
    for (size_t i = 0; i < r.size(); ++i) {
      if (w.size() <= i) w.push_back(0);
      w[i] = std::max(w[i], r[i].size());
    }
  std::string out;
  for (size_t ri = 0; ri < rows.size(); ++ri) {
    std::string line;
    for (size_t i = 0; i < rows[ri].size(); ++i) {
      std::string cell = rows[ri][i];
      if (i + 1 < rows[ri].size()) cell.resize(w[i], ' ');
      line += (i ? "  " : "") + cell;
    }
    out += line + "\n";
    if (ri == 0) {
      size_t total = 0;
      for (size_t i = 0; i < w.size(); ++i) total += w[i] + (i ? 2 : 0);
      out += std::string(total, '-') + "\n";
    }
  }
  return out;
}

std::string format_csv(const std::vector<std::vector<std::string>>& rows) {
  std::string out;
  for (const auto& r : rows) {
    for (size_t i = 0; i < r.size(); ++i) out += (i ? "," : "") + r[i];
    out += "\n";
  }
  return out;
}

std::string format_number(double v, int sig) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // std::to_chars with a precision prints exactly what "%.*e" / "%.*g" print, several times faster.
  char buf[48];
  const double a = std::abs(v);
  const bool sci = a != 0.0 && (a < 1e-3 || a >= 1e6);
  const auto r = sci ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific, sig - 1)
                     : std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, sig);
  std::string t(buf, r.ptr);
  if (sci) {  // as %g: no trailing zeros in the mantissa ("1e-05", not "1.00000e-05")
    const size_t e = t.find('e');
    size_t m = e;
    while (m > 0 && t[m - 1] == '0') --m;
    if (m > 0 && t[m - 1] == '.') --m;
    t.erase(m, e - m);
  }
  return t;
}

}  // namespace jointdyn::io
