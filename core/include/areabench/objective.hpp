#pragma once
// Shared objectives. Every number a user sees is computed here, never by a solver. Each call of
// evaluate() is counted inside the objective (IOHexperimenter style), so solvers are logged alike.
#include <atomic>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "areabench/errors.hpp"
#include "areabench/solution.hpp"

namespace areabench {

enum class Sense { Maximize, Minimize };
const char* to_string(Sense s);                 // "max" | "min" (database and JSON text)
Sense sense_from_string(const std::string& s);  // throws std::invalid_argument

struct ObjectiveValue {
  std::string name;  // e.g. "svp_variance.reduction"
  double value = 0;
  std::string unit;  // e.g. "(m/s)^2*m^2"
};

// Incremental evaluation of an additive-by-blocks path objective: push segments in path order;
// each push returns the marginal gain of that segment given all segments before it.
// Pushing all N segments of a path and reading value() equals Objective::evaluate() of that path
// (to rounding). Every push is counted in the owning objective's segment_evaluations().
class IncrementalPathEvaluator {
 public:
  virtual ~IncrementalPathEvaluator() = default;
  // Segment from (r0, z0) to (r1, z1), metres. Returns the increment of the objective.
  virtual double push(double r0, double z0, double r1, double z1) = 0;
  virtual void pop() = 0;            // undo the last push
  virtual int depth() const = 0;     // segments currently pushed
  virtual double value() const = 0;  // objective of the pushed segments
  virtual void clear() = 0;
};

class Objective {
 public:
  virtual ~Objective() = default;
  virtual std::string name() const = 0;
  virtual std::string unit() const = 0;
  virtual Sense sense() const { return Sense::Maximize; }

  // Primary value of a solution. Thread-safe for concurrent calls unless the subclass says not.
  // A value that is not finite throws NumericalError: it is never a result.
  double evaluate(const Solution& s) {
    evaluations_.fetch_add(1, std::memory_order_relaxed);
    const double v = do_evaluate(s);
    if (!std::isfinite(v)) throw NumericalError("objective '" + name() + "' evaluated to " + std::to_string(v));
    return v;
  }
  // Every reported figure for a solution (primary first), with units. Not counted.
  virtual std::vector<ObjectiveValue> details(const Solution& s) const = 0;
  // Null when the objective has no incremental form.
  virtual std::unique_ptr<IncrementalPathEvaluator> incremental() { return nullptr; }

  long long evaluations() const { return evaluations_.load(); }
  long long segment_evaluations() const { return segment_evaluations_.load(); }
  void reset_counters() {
    evaluations_ = 0;
    segment_evaluations_ = 0;
  }
  void count_segment(long long n = 1) { segment_evaluations_.fetch_add(n, std::memory_order_relaxed); }
  void count_evaluation(long long n = 1) { evaluations_.fetch_add(n, std::memory_order_relaxed); }

 protected:
  virtual double do_evaluate(const Solution& s) = 0;

 private:
  std::atomic<long long> evaluations_{0};
  std::atomic<long long> segment_evaluations_{0};
};

// Returns v, or throws NumericalError naming the first figure that is not finite. Every
// reported figure list (Problem::report, `evaluate`) goes through it.
inline std::vector<ObjectiveValue> require_finite(std::vector<ObjectiveValue> v) {
  for (const auto& o : v)
    if (!std::isfinite(o.value)) throw NumericalError("figure '" + o.name + "' evaluated to " + std::to_string(o.value));
  return v;
}

}  // namespace areabench
