#pragma once
// How a step of the evaluation fails (reading a dataset, making a tracker, running a sequence): which way,
// as an enum with its own to_string, and the detail naming what was wrong (the file and line, the tracker,
// the frame). message() is "no frames: <detail>".
#include <string>

namespace skytrack::eval {

template <class Code>
struct Failure {
  Code code;
  std::string detail;
  [[nodiscard]] std::string message() const { return std::string{to_string(code)} + ": " + detail; }
};

}  // namespace skytrack::eval
