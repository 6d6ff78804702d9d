// Block-diagonal structure of a symmetric matrix, found from its zero pattern, and the Cholesky
// factor and triangular solves done block by block.
//
// A whole-body QP's Hessian is block diagonal: a dense block on the accelerations, small blocks
// (or a diagonal) on the contact forces, a diagonal on the torques. The Cholesky factor keeps
// that structure (no fill between blocks), so L⁻¹a for a force row stays on the row's own
// block, and factorising, forward and back solves cost the sum over the blocks instead of n³/3
// and n²/2. Runs of 1 x 1 blocks are kept as one diagonal segment.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace corniche::qp::detail {

class Blocks {
 public:
  /// A contiguous diagonal block [begin, end); `diagonal` if it is a run of 1 x 1 blocks.
  struct Segment {
    int begin = 0, end = 0;
    bool diagonal = false;
  };

  /// Sizes every buffer for matrices up to max_n x max_n.
  explicit Blocks(int max_n);

  /// Finds the finest contiguous block-diagonal partition of the symmetric S (n x n, lower
  /// triangle read: S(i, j) == 0 exactly for i > j outside the blocks). With `tail` > 0 the
  /// last `tail` indices are one dense border block that may be coupled to every other
  /// (bordered block-diagonal, an arrowhead): the first n − tail are partitioned among
  /// themselves, and their factor blocks stay free of fill, the coupling going into the
  /// border's rows of L only.
  void find(const Eigen::Ref<const Eigen::MatrixXd>& S, int tail = 0);
  /// One dense block [0, n): no structure assumed.
  void set_dense(int n);

  /// End (exclusive) of the finest block holding index j (j + 1 in a diagonal run; n for a
  /// leading block coupled to the border: L⁻¹ carries it into the border).
  int block_end(int j) const { return end_[j]; }
  int segment_count() const { return static_cast<int>(segs_.size()); }
  const Segment& segment(int k) const { return segs_[k]; }
  /// Index of the segment holding j.
  int segment_of(int j) const { return seg_of_[j]; }
  /// Start of the border block (n if there is none).
  int border() const { return border_; }
  /// Whether leading segment k has a non-zero coupling to the border.
  bool coupled(int k) const { return coupled_[k] != 0; }

  /// In-place lower Cholesky of A (n x n, lower triangle read, zero outside the blocks), block
  /// by block. Returns -1 on success, else the index whose pivot was not positive.
  int cholesky(Eigen::Ref<Eigen::MatrixXd> A) const;
  /// y ← L⁻¹ y on rows [lo, hi) for y zero below lo (hi a block end: nothing is written past).
  void forward(const Eigen::Ref<const Eigen::MatrixXd>& L, double* y, int lo, int hi) const;
  /// y ← L⁻ᵀ y (y of size n).
  void backward(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::Ref<Eigen::VectorXd> y) const;
  /// Y ← L⁻¹ Y for the k columns of Y (n x k): column j is read from row lo[j] on (zero from
  /// the start of that row's segment, stale above it) and written only on the segments it
  /// touches. Columns are taken in runs of adjacent columns non-zero on a segment, so each
  /// segment costs a few matrix products instead of one triangular solve per column (the same
  /// arithmetic as forward(), summed in another order). touch (segment_count() x k, column
  /// major by segment: touch[s k + j]) receives whether column j is non-zero on segment s.
  void forward_columns(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::Ref<Eigen::MatrixXd> Y,
                       const int* lo, char* touch) const;

 private:
  std::vector<Segment> segs_;  // (≤ max_n)
  std::vector<int> end_;       // (max_n)
  std::vector<int> seg_of_;    // (max_n)
  std::vector<char> coupled_;  // (≤ max_n) per segment: rows of the border non-zero
  int n_ = 0, border_ = 0;
};

}  // namespace corniche::qp::detail
