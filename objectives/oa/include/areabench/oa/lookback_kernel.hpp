#pragma once
// Fast window evaluation for look-back and other segment-DFS solvers on the SVP-variance objective
// (diagonal weight factor B = diag(b), Eq. 5.19 / 7.3). Same block-Cholesky mathematics as
// IncrementalOa::push_data, with two savings that do not change the result beyond ~1e-10 relative:
//  - each segment's data block (project_segment), its signal+noise covariance and its rows of
//    (G Bᵀ)ᵀ are computed once per segment (SegmentBlockSet::add) and reused by every window;
//  - only SVP points inside the correlation footprint enter the products: a point whose
//    correlation with every datum of a block is below rho_cut (exp(-d²/2L²) < 1e-10 by default,
//    in range and depth separately) gets no column for that block. Points deeper than the cut
//    below the deepest OA node are dropped altogether.
// A linearised-TL objective (dense B) does not use this file; it goes through
// Objective::incremental().
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "areabench/oa/oa.hpp"

namespace areabench::oa {

// A segment for SegmentBlockSet::add_all: (r0,z0)->(r1,z1) in metres, include_end as for add().
struct SegmentSpec {
  double r0, z0, r1, z1;
  bool include_end;
};

// Immutable once built; share one set between threads, give each thread its own BlockWindow.
class SegmentBlockSet {
 public:
  // b_diag: the diagonal weight factor over the model's active SVP points (√w for SVP variance).
  SegmentBlockSet(const OaModel& model, Eigen::VectorXd b_diag, double rho_cut = 1e-10);
  // Segment (r0,z0)->(r1,z1), metres; include_end adds the final waypoint's sample (the same
  // convention as OaPathEvaluator: true for the segment that ends at the maximum range).
  // Returns the block id. Not thread-safe.
  int add(double r0, double z0, double r1, double z1, bool include_end);
  // Adds every segment in order (ids size() .. size() + segs.size() - 1), the blocks computed on
  // `threads` threads of parallel.hpp's pool. A block depends only on its segment and the model,
  // so the set is bit-identical to the one add() builds one by one. `stop` (optional, called from
  // the worker threads, must be thread-safe) is polled per segment; when it returns true the
  // remaining blocks are skipped and add_all returns false, leaving the set unchanged.
  // Not thread-safe with other calls on the set.
  bool add_all(const std::vector<SegmentSpec>& segs, int threads, const std::function<bool()>& stop = {});
  int size() const { return static_cast<int>(blocks_.size()); }
  int block_rows(int id) const { return static_cast<int>(blocks_[id].ir.size()); }
  int columns() const { return static_cast<int>(cols_.size()); }  // SVP points kept after the depth cut
  int block_c0(int id) const { return blocks_[id].c0; }  // the block's column interval [c0, c1)
  int block_c1(int id) const { return blocks_[id].c1; }
  const OaModel& model() const { return model_; }

 private:
  friend class BlockWindow;
  struct Block;
  Block make_block(double r0, double z0, double r1, double z1, bool include_end, DataSet& scratch) const;
  struct Block {
    std::vector<int> ir, iz;    // OA-grid indices of the data
    std::vector<double> sig;    // σ at the data nodes, m/s
    Eigen::MatrixXd K;          // Cov(d_b, d_b) incl. noise Rω/N_i, (m/s)²
    Eigen::MatrixXd H;          // m_b x (c1 - c0): (G_b Bᵀ)ᵀ over the kept columns c0..c1-1
    int c0 = 0, c1 = 0;
  };
  const OaModel& model_;
  Eigen::VectorXd b_;
  double cut_r_m_ = 0, cut_z_m_ = 0;
  std::vector<int> cols_;         // kept SVP point indices, range-major (as in OaModel)
  std::vector<double> col_r_;     // their ranges, m (non-decreasing)
  std::vector<double> rr_, rz_;   // OA-OA correlation by index difference (Eq. 5.16)
  std::vector<Block> blocks_;
  DataSet scratch_;
};

// Block-Cholesky stack of segment blocks. push() returns the increment of Σ b_i² UR_ii, i.e. the
// marginal reduction of that segment given the blocks below it; pop() is O(1).
class BlockWindow {
 public:
  explicit BlockWindow(const SegmentBlockSet& set);
  double push(int block);  // throws NotPositiveDefinite
  void pop();
  // Increments of each of `count` blocks pushed alone on the current stack (the stack is left
  // unchanged): the leaf step of a window DFS, batched so that the triangular solve with the
  // prefix factor and the product with its whitened rows are done once for all children.
  void child_gains(const int* blocks, int count, double* gains);

  // Incremental form of child_gains for a DFS that fixes the children first and then pushes the
  // history below them (windows sharing their middle segments share this work): begin_children
  // computes, for the current stack, A = L⁻¹ K_{stack,B} and M = H_B − Aᵀ Y over the columns
  // [col_lo, col_hi) ∪ the children's ∪ the stack's; every later push appends A's rows for the new
  // block and subtracts its term from M and from each child's Schur complement (one
  // mb x rows x w product instead of a whole window's); leaf_gains gives the children's increments
  // on the current stack. Pops below the depth of begin_children are not allowed while active.
  void begin_children(const int* blocks, int count, int col_lo, int col_hi);
  void leaf_gains(double* gains);
  void end_children() { kids_.active = false; }
  void clear();
  int depth() const { return static_cast<int>(stack_.size()); }
  double value() const { return stack_.empty() ? 0.0 : stack_.back().value; }

 private:
  struct Level {
    int m = 0, c0 = 0, c1 = 0;  // state before the push
    double value = 0;           // objective after the push
  };
  void reserve(int m);
  const SegmentBlockSet& set_;
  int m_ = 0, c0_ = 0, c1_ = 0;
  std::vector<int> ir_, iz_;
  std::vector<double> sig_;
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::MatrixXd L_;
  RowMatrix Y_;  // whitened rows L⁻¹ (G Bᵀ)ᵀ, one row per datum (row-major for the AVX2 kernel)
  std::vector<Level> stack_;
  std::vector<double> A_, S_, M_;  // child_gains scratch, grown on demand
  void kids_push(int ma, int mb, int n0, int n1);  // after a push: children's A rows, M, S
  struct Kids {
    bool active = false;
    std::vector<int> ids, row0;  // child blocks and their first row in A / M
    int rows = 0, n0 = 0, n1 = 0, depth0 = 0, level = 0;
    std::vector<double> A;                  // (stack data) x rows, row-major
    std::vector<std::vector<double>> M, S;  // per level above depth0 (kept, reused): rows x (n1-n0); Σ mb²
    std::vector<int> s_off;                 // offset of child c's Schur block in S[level]
    struct Pending {                        // M[level] = M[level-1] − A_bᵀ Y_b not applied yet
      int ma = 0, mb = 0, q0 = 0, q1 = 0;   // block rows [ma, ma+mb) of A and Y, columns [q0, q1)
    };
    std::vector<Pending> pend;
  } kids_;
  void kids_materialize(int level);
  std::vector<double> leaf_S_, leaf_M_;
  int stack_block_ = -1;  // block of the push in progress (for kids_push)
};

}  // namespace areabench::oa
