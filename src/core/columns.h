// Named groups of numeric columns: how a record (a row of trace.csv) is described. A group is a scalar
// ("speed"), a vector ("x0".."x2", "h_0".."h_2") or a matrix ("C_0_0".."C_2_2"), with one unit and one meaning
// for all its columns. The controller describes its internals this way and the experiment its own columns,
// so that one schema (src/experiment/record.h) names every column, writes the header and documents it.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace gso {

struct ColumnGroup {
  enum class Shape { Scalar, Vector, Matrix };
  std::string name;  // "speed", "x", "C"
  Shape shape = Shape::Scalar;
  int rows = 1, cols = 1;       // Vector: rows entries; Matrix: rows x cols, row-major
  std::string separator = "_";  // between the name and an index: "" gives x0, "_" gives h_0 and C_0_1
  std::string unit;             // SI unit, "" when dimensionless
  std::string description;
  std::vector<std::string> labels;  // Vector: names the entries instead of 0, 1, ... ("x", "y", "z")

  static ColumnGroup scalar(std::string name, std::string unit, std::string description) {
    return {std::move(name), Shape::Scalar, 1, 1, "_", std::move(unit), std::move(description), {}};
  }
  static ColumnGroup vector(std::string name, int n, std::string separator, std::string unit, std::string description) {
    return {std::move(name), Shape::Vector, n, 1, std::move(separator), std::move(unit), std::move(description), {}};
  }
  static ColumnGroup matrix(std::string name, int rows, int cols, std::string unit, std::string description) {
    return {std::move(name), Shape::Matrix, rows, cols, "_", std::move(unit), std::move(description), {}};
  }
  // A vector whose entries have names: pos_x, pos_y, pos_z.
  static ColumnGroup labelled(std::string name, std::vector<std::string> labels, std::string unit,
                              std::string description) {
    const int n = static_cast<int>(labels.size());
    return {std::move(name), Shape::Vector, n, 1, "_", std::move(unit), std::move(description), std::move(labels)};
  }

  int size() const { return shape == Shape::Scalar ? 1 : shape == Shape::Vector ? rows : rows * cols; }
  // The column names, in the order their values are written.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    if (shape == Shape::Scalar) {
      out.push_back(name);
    } else if (shape == Shape::Vector) {
      for (int i = 0; i < rows; ++i) {
        out.push_back(name + separator + (labels.empty() ? std::to_string(i) : labels[static_cast<size_t>(i)]));
      }
    } else {
      for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) out.push_back(name + "_" + std::to_string(i) + "_" + std::to_string(j));
      }
    }
    return out;
  }
  // How the group is named in documentation: "speed", "x0..x2", "C_i_j (3 x 3)".
  std::string pattern() const {
    if (shape == Shape::Scalar) return name;
    if (shape == Shape::Vector && !labels.empty()) {
      std::string list;
      for (const auto& n : names()) list += (list.empty() ? "" : ", ") + n;
      return list;
    }
    if (shape == Shape::Vector) {
      return rows == 1 ? name + separator + "0"
                       : name + separator + "0.." + name + separator + std::to_string(rows - 1);
    }
    return name + "_i_j (" + std::to_string(rows) + " x " + std::to_string(cols) + ")";
  }
};

// The names of all columns of `groups`, in order.
inline std::vector<std::string> columnNames(const std::vector<ColumnGroup>& groups) {
  std::vector<std::string> out;
  for (const auto& g : groups) {
    for (auto& n : g.names()) out.push_back(std::move(n));
  }
  return out;
}

}  // namespace gso
