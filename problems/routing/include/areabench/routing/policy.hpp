#pragma once
// The on-board part of adaptive routing (thesis Ch. 7.4, Eq. 7.5-7.8): a trained policy over a
// candidate tree, read from a policy file, that maps the CTD samples flown so far to the next
// waypoint. No PE, no OA, no Eigen: it loads in milliseconds and decides in microseconds, so it
// can run on a vehicle. The file format is documented in problems/routing/README.md.
//
// Model. Candidates are complete paths z0..zN at ranges k·Δr (candidate 0 = the base path). They
// form a tree by common prefixes; a decision node is a prefix z0..zk (the vehicle is at waypoint
// k) after which candidates continue with different z_{k+1} (the children). The state x_k is
// summarised by features: the CTD sound speeds of every flown segment 1..k (or the last `window`
// segments) split into `groups` runs of consecutive samples and averaged (m/s), standardised by
// the training mean and standard deviation of each feature.
//
// Rules at a decision node with training features x^i (standardised) and Q factors Q^i(u):
// - kernel_q (Eq. 7.5/7.8): u* = argmin_u  Σ_i w_i Q^i(u) + h(u), w_i = f(D_i) / Σ_j f(D_j),
//   f(d) = exp(-d²/L), D_i = ||x - x^i||₂ (weights NORMALISED, so the kernel term is a local
//   average in the terminal-cost unit); h(u) = h·q_scale for every child but the reference child
//   (the base path's), 0 for it; q_scale = mean training Q of the reference child.
// - knn (Fig. 7-14): the k nearest training points vote for their best child (a child other than
//   the reference needs Q^i(u) + h·q_scale < Q^i(ref)); the majority wins, ties go to the
//   reference child (then to the lower index).
// - static: always the reference child (the base path).
// - oracle: the best candidate in hindsight; not flyable (needs the future), route() refuses it.
// - replan, rollout: receding-horizon planning on the OA posterior (the problem flies them with
//   the PE and OA, areabench/problems/adaptive_routing.hpp); this library has neither, so
//   decide() and route() refuse them.
#include <cstdint>
#include <string>
#include <vector>

namespace areabench::routing {

inline constexpr const char* kPolicyFormat = "areabench-routing-policy";
inline constexpr int kPolicyVersion = 1;          // raw features (the thesis's): unchanged files
inline constexpr int kPolicyVersionProjected = 2; // features.space posterior / both (an older reader refuses it)

enum class Rule { KernelQ, Knn, Static, Oracle, Replan, Rollout };
// What the kernel / knn distance is measured on (issue 26): the standardised raw features x (the
// thesis's), the posterior-mean features P·x (a linear map fitted on the training truths: the
// best linear predictor of the sound speed each child flies next / later, standardised), or both.
enum class FeatureSpace { Raw, Posterior, Both };
const char* to_string(FeatureSpace s);           // "raw" | "posterior" | "both"
FeatureSpace parse_feature_space(const std::string& s);  // invalid_argument
const char* to_string(Rule r);
Rule parse_rule(const std::string& s);  // "kernel_q" | "knn" | "static" | "oracle" | "replan" | "rollout"; invalid_argument

struct CtdSample {
  double r_m = 0, z_m = 0;  // position, metres (range from the start, depth down)
  double c_m_s = 0;         // measured sound speed, m/s
};

struct DecisionNode {
  int stage = 0;                       // k: at waypoint k, choosing z_{k+1}
  std::vector<double> prefix_m;        // z0..zk, metres
  std::vector<double> children_m;      // the possible z_{k+1}, metres
  int reference = 0;                   // child with h = 0 (on the lowest-index candidate through here)
  std::vector<std::vector<int>> child_candidates;  // candidates continuing through each child
  int first_segment = 1;               // features use segments first_segment..stage
  std::vector<double> feature_mean, feature_sd;    // training statistics, m/s (sd > 0)
  int train_count = 0;                 // T_train
  // FeatureSpace Posterior / Both: projection rows (projected x dims), applied to the standardised
  // raw features; empty for Raw.
  int projected = 0;
  std::vector<double> projection;
  std::vector<double> train_x;         // T x space_dims(), standardised, row-major
  std::vector<double> train_q;         // T x children, terminal-cost unit, row-major
  double q_scale = 0;                  // mean training Q of the reference child
  double L = 1;                        // kernel width (standardised units²), > 0
  int k = 5;                           // knn neighbours, >= 1
  int dims() const { return static_cast<int>(feature_mean.size()); }  // raw features
  bool raw_in_space = true;            // the raw features are part of the distance (Raw, Both)
  int space_dims() const { return (raw_in_space ? dims() : 0) + projected; }
  int scratch_size() const { return 2 * dims() + projected + train_count + 1; }  // decide()'s scratch
  int child_count() const { return static_cast<int>(children_m.size()); }
};

struct Policy {
  Rule rule = Rule::KernelQ;
  int groups = 4;                      // g: feature groups per segment
  int window = 0;                      // segments of history in the features (0: all)
  FeatureSpace space = FeatureSpace::Raw;
  double h = 0;                        // conservatism, relative to q_scale (dimensionless)
  double stage_spacing_m = 1000;       // Δr between waypoints
  double sample_spacing_m = 1.54;      // v·dt along the path (segment completion tolerance)
  double depth_tolerance_m = 1;        // route(): flown samples must stay this close to the policy's path
  std::vector<std::vector<double>> candidates;  // z0..zN each; [0] = base path
  std::vector<DecisionNode> nodes;     // decision nodes, by stage then prefix
  std::string meta_json = "{}";        // free provenance (instance, terminal cost, training), kept verbatim
  int stages() const { return candidates.empty() ? 0 : static_cast<int>(candidates[0].size()) - 1; }
};

// Parses / writes the versioned policy file. Errors name the file and the field (InputError).
Policy parse_policy(const std::string& text, const std::string& file_label);
Policy load_policy(const std::string& path);
std::string policy_to_json(const Policy& p);

// Decision nodes of a candidate tree (stage, prefix, children, reference child, which candidates
// continue through each child); training fields empty. Throws std::invalid_argument when the
// candidates do not share z0, differ in length, or repeat.
std::vector<DecisionNode> tree_nodes(const std::vector<std::vector<double>>& candidates, int window);

// Raw features of one segment: the mean of each of `groups` runs of consecutive samples (the
// first n mod g runs one sample longer), m/s. Fewer samples than groups: the last ones repeat.
void segment_features(const CtdSample* samples, int n, int groups, double* out);

// What a source of segment features gives a tree walk: raw features (groups values, m/s) of
// segment s (1..N) flown from z_{s-1} to z_s.
class FeatureSource {
 public:
  virtual ~FeatureSource() = default;
  virtual const double* segment(int s, double z_from, double z_to) const = 0;
};

struct Choice {
  int child = 0;               // index into node.children_m
  std::vector<double> score;   // per child: kernel Q + h (kernel_q), votes (knn), empty otherwise
};
// One decision at a node from the raw features of segments node.first_segment..node.stage,
// concatenated (dims values); scratch holds node.scratch_size() values. Oracle policies throw
// std::logic_error.
Choice decide(const Policy& p, const DecisionNode& node, const double* raw_features, double* scratch);

// Follows the policy from the start through `stages` segments (0..N) with features from src;
// returns the waypoints z0..z_stages and, when stages == N, sets *candidate to the candidate
// flown. Records the decisions taken (node index, child) when `decisions` is given.
std::vector<double> walk(const Policy& p, const FeatureSource& src, int stages, int* candidate,
                         std::vector<std::pair<int, int>>* decisions = nullptr);

struct RouteResult {
  int stage = 0;                     // completed segments k (the vehicle is at waypoint k)
  bool finished = false;             // k == N: no next waypoint
  double next_range_m = 0, next_depth_m = 0;
  std::vector<double> path_m;        // z0..z_{k+1} as the policy flies it (z0..zN when finished)
  int node = -1;                     // decision node used at waypoint k, -1 if no choice there
  Choice choice;
};
// The on-board entry point: CTD samples flown so far (in flight order) -> next waypoint. The
// flown prefix is re-derived from the data by the policy's own earlier decisions and checked
// against the sample depths; throws std::invalid_argument when the data do not follow it.
RouteResult route(const Policy& p, const std::vector<CtdSample>& samples);

// CSV with a header naming columns r_m, z_m, c_m_s (any order, extra columns ignored; '#'
// comment lines). Errors name the file, the line and the column (InputError).
std::vector<CtdSample> read_ctd_csv(const std::string& path);

}  // namespace areabench::routing
