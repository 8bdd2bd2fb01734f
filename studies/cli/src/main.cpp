// The `escape` command-line tool; all of its logic lives in the escape_cli library.

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "escape/cli/cli.hpp"

int main(int argc, char** argv) {
  const int code = escape::cli::run(argc, argv, std::cout, std::cerr);
  // Standard output is buffered: a full disk or a closed pipe shows only when the buffer is
  // written. A result that did not reach its reader is a failure, not a success.
  // (run() reports a failure it saw when it flushed; this catches what is left.)
  errno = 0;
  if (!std::cout.fail() && (std::fflush(stdout) != 0 || std::ferror(stdout) != 0)) {
    const int error = errno;
    std::cerr << "escape: error: cannot write standard output"
              << (error != 0 ? std::string(": ") + std::strerror(error) : std::string()) << "\n";
    return code != escape::cli::kExitSuccess ? code : escape::cli::kExitFailure;
  }
  return code;
}
