#pragma once
// The flags every command line of bulk/ ends its parsing with: --version, --help (-h), and an
// unknown argument (the usage on stderr, exit status 2).
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include "mesocontact/version.hpp"

namespace mesocontact::bulk::cli {

// argv read flag by flag: while (args.next()) { if (args.flag == "--out") out = args.value(); ... }
struct Arguments {
  Arguments(int count, char** values) : argc(count), argv(values) {}
  int argc;
  char** argv;
  int i = 0;
  std::string flag;
  bool next() {
    if (++i >= argc) return false;
    flag = argv[i];
    return true;
  }
  std::string value() {  // the flag's value, the next argument
    if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
    return argv[++i];
  }
  int threads() {  // --threads N: an integer in [0, 4096] (0: all cores)
    const std::string t = value();
    std::size_t used = 0;
    int n = -1;
    try {
      n = std::stoi(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || n < 0 || n > 4096) throw std::invalid_argument(flag + " must be an integer in [0, 4096], got " + t);
    return n;
  }
};

// The exit status for argument `a`, which none of the command's own flags took.
inline int last_flag(const std::string& a, void (*usage)(std::FILE*)) {
  if (a == "--version") {
    std::printf("mesocontact %s\n", mesocontact::version);
    return 0;
  }
  if (a == "--help" || a == "-h") {
    usage(stdout);
    return 0;
  }
  usage(stderr);
  std::fprintf(stderr, "unknown argument %s\n", a.c_str());
  return 2;
}

}  // namespace mesocontact::bulk::cli
