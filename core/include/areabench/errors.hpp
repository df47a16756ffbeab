#pragma once
// Error types shared by every layer. The CLI maps InputError and InfeasibleSolution to exit code 2.
#include <stdexcept>
#include <string>

namespace areabench {

// Bad user input: names the file, the field path (JSON-pointer-like, "svp.Lr_m") and what was
// expected. what() is the full human-readable message.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string expected);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& expected() const { return expected_; }

 private:
  std::string file_, field_, expected_;
};

// A solution that breaks a constraint: names the segment (or parameter) and the constraint.
class InfeasibleSolution : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A covariance matrix that should be positive definite is not (numerically). Never a NaN instead.
class NotPositiveDefinite : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A computed figure that is not finite (NaN, ±inf) although the input passed validation: a
// numerical failure of ours, not the user's (the CLI exits 1 and says so). Never a result.
class NumericalError : public std::runtime_error {
 public:
  explicit NumericalError(const std::string& what)
      : std::runtime_error("numerical failure (not caused by the input as validated; please report it): " + what) {}
};

}  // namespace areabench
