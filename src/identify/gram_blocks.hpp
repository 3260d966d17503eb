// jointdyn/identify/gram_blocks.hpp: INTERNAL. Sums of outer products of rows, block by block
// (the compressed residuals' [J r]^T [J r], identify/record_cost.cpp): plain, and centred with
// the mean kept apart. Eigen only.
#pragma once
#include <Eigen/Dense>

namespace jointdyn::identify::internal::gram {

// Columns [d r/d theta (6), d r/d motor terms (0 or 3), d r/d extra (6), r].
constexpr Eigen::Index kBlockRows = 256;

//! The columns of a block of rows that vary, and the value of each constant one (0 for the
//! many that are identically zero: Ke when tied, the offsets of the other channels, d i / d q0).
//! Only the varying ones enter the block's matrix product: the constant ones' entries are
//! their value times the varying columns' sums (8 of 13 columns vary in a position + current
//! record, so the products cost 36 instead of 91 entries per row).
template <int kCols>
struct ColumnSplit {
  int nv = 0, nk = 0;
  int var[kCols], con[kCols];
  double value[kCols];
  template <typename Block>
  ColumnSplit(const Block& blk, Eigen::Index used) {
    for (int c = 0; c < kCols; ++c) {
      const double* col = blk.col(c).data();
      const double v0 = col[0];
      Eigen::Index k = 1;
      while (k < used && col[k] == v0) ++k;
      if (k < used) var[nv++] = c;
      else con[nk] = c, value[nk++] = v0;
    }
  }
};

//! G(var, var) += the products of the varying columns of X (used rows; dot products, which
//! Eigen vectorizes: at 8 columns this beat its general matrix product 3x).
template <int kCols, typename Block, typename Gram>
void add_products(const Block& X, Eigen::Index used, const ColumnSplit<kCols>& sp, Gram* G) {
  for (int i = 0; i < sp.nv; ++i) {
    const auto ci = X.col(sp.var[i]).head(used);
    for (int j = 0; j <= i; ++j) {
      const double p = ci.dot(X.col(sp.var[j]).head(used));
      (*G)(sp.var[i], sp.var[j]) += p;
      if (j != i) (*G)(sp.var[j], sp.var[i]) += p;
    }
  }
}

//! Sum of the outer products of rows, block by block.
template <int kCols>
struct PlainAccumulator {
  using Gram = Eigen::Matrix<double, kCols, kCols>;
  using RowBlock = Eigen::Matrix<double, Eigen::Dynamic, kCols>;
  RowBlock blk = RowBlock(kBlockRows, kCols);
  Eigen::Index used = 0;
  Gram G = Gram::Zero();
  void flush() {
    if (used == 0) return;
    const ColumnSplit<kCols> sp(blk, used);
    add_products(blk, used, sp, &G);
    double sum[kCols];
    for (int j = 0; j < sp.nv; ++j) sum[j] = blk.col(sp.var[j]).head(used).sum();
    const double nb = static_cast<double>(used);
    for (int k = 0; k < sp.nk; ++k) {
      const double c = sp.value[k];
      if (c == 0.0) continue;
      for (int j = 0; j < sp.nv; ++j) {
        G(sp.con[k], sp.var[j]) += c * sum[j];
        G(sp.var[j], sp.con[k]) += c * sum[j];
      }
      for (int l = 0; l < sp.nk; ++l) G(sp.con[k], sp.con[l]) += nb * c * sp.value[l];
    }
    used = 0;
  }
};
//! Mean and centred sum of outer products of rows (Chan et al.'s pairwise update per block), so
//! centring a position record with a large offset loses nothing to cancellation. A constant
//! column's mean is its value and its centred entries are 0, exactly.
template <int kCols>
struct CentredAccumulator {
  using Gram = Eigen::Matrix<double, kCols, kCols>;
  using RowBlock = Eigen::Matrix<double, Eigen::Dynamic, kCols>;
  RowBlock blk = RowBlock(kBlockRows, kCols);
  RowBlock cblk = RowBlock(kBlockRows, kCols);  //!< the varying columns, centred
  Eigen::Index used = 0;
  double count = 0;
  Eigen::Matrix<double, 1, kCols> mean = Eigen::Matrix<double, 1, kCols>::Zero();
  Gram M = Gram::Zero();
  void flush() {
    if (used == 0) return;
    const double nb = static_cast<double>(used);
    const ColumnSplit<kCols> sp(blk, used);
    Eigen::Matrix<double, 1, kCols> mb;
    for (int k = 0; k < sp.nk; ++k) mb(sp.con[k]) = sp.value[k];
    for (int i = 0; i < sp.nv; ++i) {
      const int c = sp.var[i];
      mb(c) = blk.col(c).head(used).mean();
      cblk.col(c).head(used) = blk.col(c).head(used).array() - mb(c);
    }
    add_products(cblk, used, sp, &M);
    const Eigen::Matrix<double, 1, kCols> delta = mb - mean;
    const double n = count + nb;
    M += (count * nb / n) * (delta.transpose() * delta);
    mean += (nb / n) * delta;
    count = n;
    used = 0;
  }
};

}  // namespace jointdyn::identify::internal::gram
