#pragma once
/// \file point_arrays.hpp
/// The control points as arrays in the caller's memory, read in place: photo coordinates
/// (n × 2), ground coordinates (n × 3) and, optionally, per-point σ, ρ, weights and names, each
/// with its own strides (an Eigen matrix of either storage order, a Map, a block, a
/// std::vector of Eigen vectors, an array of structs, a numpy array). Problem::arrays holds
/// them; nothing is copied, so the arrays must outlive every call that reads the problem.
///
/// The adjustment reads every problem's points this way: detail::points_of() gives the
/// records of Problem::points the same view, with a row stride of sizeof(ControlPoint).

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace resection {

/// Rows i = 0 … n−1 of K values of type T in memory someone else owns: value (i, k) at the
/// byte offset i·row_stride + k·col_stride from the first (the strides of numpy; a row stride
/// of 0 repeats one row). A view: it copies nothing and owns nothing.
template <typename T, int K = 1>
class StridedRows {
 public:
  /// One row: T for K = 1, else a K-vector.
  using Row = std::conditional_t<K == 1, T, Eigen::Matrix<T, K, 1>>;

  /// No rows.
  StridedRows() = default;

  /// `rows` rows from `data`, strides in bytes (default: K contiguous values per row, rows one
  /// after another). A null `data` with rows > 0 is not well_formed().
  StridedRows(const T* data, std::size_t rows,
              std::ptrdiff_t row_stride = std::ptrdiff_t(K * sizeof(T)),
              std::ptrdiff_t col_stride = std::ptrdiff_t(sizeof(T)))
      : rows_(rows), row_stride_(row_stride), null_(data == nullptr && rows > 0) {
    set_columns(data, col_stride);
  }

  /// An Eigen matrix, Map, Ref or block of n rows and K columns with direct access to its
  /// coefficients, of either storage order (other column counts, or a null Map: not
  /// well_formed(), which validate() reports). It views the matrix's memory: a block or a Ref
  /// of a temporary would dangle (those of a temporary matrix itself are refused here).
  template <class Derived>
  StridedRows(const Eigen::DenseBase<Derived>& m)  // NOLINT(google-explicit-constructor)
      : rows_(std::size_t(m.rows())),
        row_stride_(std::ptrdiff_t(m.derived().rowStride() * Eigen::Index(sizeof(T)))),
        columns_(m.cols()),
        null_(m.derived().data() == nullptr && m.size() > 0) {
    static_assert(std::is_same<typename Derived::Scalar, T>::value,
                  "the matrix's scalar type must be the problem's");
    static_assert((Eigen::internal::traits<Derived>::Flags & Eigen::DirectAccessBit) != 0,
                  "a view needs a matrix with direct access to its coefficients (a Matrix, "
                  "Map, Ref or block); evaluate an expression into a named matrix first");
    set_columns(m.derived().data(),
                std::ptrdiff_t(m.derived().colStride() * Eigen::Index(sizeof(T))));
  }
  /// Not from a temporary matrix (`make()`, `(a * b).eval()`) or a temporary Ref (which may
  /// hold a copy): either would be gone before the problem is solved.
  template <class Derived>
  StridedRows(Eigen::PlainObjectBase<Derived>&&) = delete;
  template <class Derived>
  StridedRows(const Eigen::PlainObjectBase<Derived>&&) = delete;
  template <class P, int O, class S>
  StridedRows(Eigen::Ref<P, O, S>&&) = delete;
  template <class P, int O, class S>
  StridedRows(const Eigen::Ref<P, O, S>&&) = delete;

  /// A std::vector of K-vectors (std::vector<Eigen::Vector3d>), or of values for K = 1.
  StridedRows(const std::vector<Row>& v)  // NOLINT(google-explicit-constructor)
      : StridedRows(v.empty() ? nullptr : reinterpret_cast<const T*>(v.data()), v.size(),
                    std::ptrdiff_t(sizeof(Row))) {
    static_assert(sizeof(Row) == K * sizeof(T), "a row must be K contiguous values");
  }
  StridedRows(std::vector<Row>&&) = delete;
  StridedRows(const std::vector<Row>&&) = delete;

  /// One row of K contiguous values at `value`, repeated `rows` times (row stride 0).
  static StridedRows repeat(const T* value, std::size_t rows) {
    return StridedRows(value, rows, 0, std::ptrdiff_t(sizeof(T)));
  }

  std::size_t size() const { return rows_; }
  bool empty() const { return rows_ == 0; }
  /// False when it was made from an Eigen matrix without K columns, or from null data with
  /// rows > 0.
  bool well_formed() const { return columns_ == K && !null_; }
  /// True when it was made from null data with rows > 0.
  bool null_data() const { return null_; }

  /// Value k of row i.
  const T& operator()(std::size_t i, int k = 0) const {
    return *reinterpret_cast<const T*>(column_[k] + std::ptrdiff_t(i) * row_stride_);
  }
  /// Row i (a copy of its K values).
  Row operator[](std::size_t i) const {
    if constexpr (K == 1) {
      return (*this)(i);
    } else {
      Row r;
      for (int k = 0; k < K; ++k) r(k) = (*this)(i, k);
      return r;
    }
  }

 private:
  /// The first value of each column: one base per column, so that the value's address is
  /// base + i·row_stride whatever the layout (the loops of the adjustment keep the K bases in
  /// registers and step one offset).
  void set_columns(const T* data, std::ptrdiff_t col_stride) {
    if (data == nullptr) return;  // no columns (null_ says whether rows were claimed)
    const auto* first = reinterpret_cast<const unsigned char*>(data);
    for (int k = 0; k < K; ++k) column_[k] = first + std::ptrdiff_t(k) * col_stride;
  }

  const unsigned char* column_[K] = {};
  std::size_t rows_ = 0;
  std::ptrdiff_t row_stride_ = 0;
  Eigen::Index columns_ = K;
  bool null_ = false;
};

/// The control points of a problem as the caller's arrays, one row per point (see the file
/// comment). `image` and `ground` are required; an empty optional array means its default for
/// every point, as a ControlPoint's defaults do.
template <typename Scalar = double>
struct PointArrays {
  StridedRows<Scalar, 2> image;   ///< observed x, y [mm], image frame
  StridedRows<Scalar, 3> ground;  ///< X, Y, Z [m], ground frame
  /// σx, σy [mm] of each point's photo coordinates; empty (or a row of NaN):
  /// Problem::image_sigma.
  StridedRows<Scalar, 2> sigma;
  StridedRows<Scalar, 1> rho;     ///< correlation ρxy, |ρ| < 1; empty: 0
  StridedRows<Scalar, 1> weight;  ///< factor on the weight matrix, > 0; empty: 1
  /// σX, σY, σZ [m] of each point's ground coordinates (0: fixed); empty (or a row of NaN):
  /// Problem::ground_sigma.
  StridedRows<Scalar, 3> ground_sigma;
  /// The points' names (e.g. a std::vector<std::string>); empty: "#i", i the row counted from 0.
  StridedRows<std::string, 1> id;
  /// Lines of a file the points came from (for messages); empty: 0, none.
  StridedRows<int, 1> line;

  /// The number of points: the rows of `image`.
  std::size_t size() const { return image.size(); }
  /// True when neither `image` nor `ground` is given (the optional arrays are not looked at).
  bool empty() const { return image.empty() && ground.empty(); }
  /// The name of point i: its id, or "#i".
  std::string point_id(std::size_t i) const { return id.empty() ? "#" + std::to_string(i) : id(i); }
};

}  // namespace resection
