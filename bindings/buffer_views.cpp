// Strict conversion of Python buffers and small values into the core's types.
// Buffers are read through the buffer protocol (no Python lists, no per-element
// Python calls): one memcpy when the buffer is C-contiguous, a strided gather in C++
// when it is not, then a validation pass over the copied values.
#include "buffer_views.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include "strata/math/transform.h"

namespace strata::bindings {

std::string FieldName::str() const {
  std::string s(kind);
  if (!owner.empty()) s += " '" + std::string(owner) + "'";
  s += ": ";
  s += field;
  return s;
}

namespace {

std::string type_name(py::handle obj) {
  return py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>();
}

/// The element type of a buffer, from its struct-module format string.
struct ElementType {
  char kind = 0;      ///< format character without byte-order prefix
  bool foreign_order = false;  ///< big-endian on this little-endian machine
  py::ssize_t itemsize = 0;
  std::string format;  ///< the full format string, for messages

  bool is_float32() const { return !foreign_order && kind == 'f' && itemsize == 4; }
  bool is_int32() const { return !foreign_order && (kind == 'i' || kind == 'l') && itemsize == 4; }
  bool is_uint32() const { return !foreign_order && (kind == 'I' || kind == 'L') && itemsize == 4; }

  std::string describe() const {
    std::string name;
    switch (kind) {
      case 'f': case 'd': case 'e': name = "float" + std::to_string(8 * itemsize); break;
      case 'b': case 'h': case 'i': case 'l': case 'q': name = "int" + std::to_string(8 * itemsize); break;
      case 'B': case 'H': case 'I': case 'L': case 'Q': name = "uint" + std::to_string(8 * itemsize); break;
      case '?': name = "bool"; break;
      default: name = "format '" + format + "'"; break;
    }
    if (foreign_order) name += " (big-endian)";
    return name;
  }
};

/// RAII holder of a Py_buffer with strides and format.
class BufferView {
 public:
  BufferView(py::handle obj, const FieldName& name) {
    if (!PyObject_CheckBuffer(obj.ptr())) {
      throw py::type_error(name.str() +
                           ": expected a buffer (numpy array, array.array or memoryview), got " +
                           type_name(obj));
    }
    if (PyObject_GetBuffer(obj.ptr(), &view_, PyBUF_STRIDES | PyBUF_FORMAT) != 0) {
      PyErr_Clear();
      throw py::type_error(name.str() + ": the " + type_name(obj) +
                           " does not expose a strided buffer");
    }
    const char* f = view_.format ? view_.format : "B";
    while (*f == '@' || *f == '=' || *f == '<' || *f == '>' || *f == '!') {
      if (*f == '>' || *f == '!') element_.foreign_order = true;
      ++f;
    }
    // A multi-character format (struct, repeat count) is never a plain scalar.
    element_.kind = (f[0] != 0 && f[1] == 0) ? f[0] : 0;
    element_.format = view_.format ? view_.format : "";
    element_.itemsize = view_.itemsize;
  }
  ~BufferView() { PyBuffer_Release(&view_); }
  BufferView(const BufferView&) = delete;
  BufferView& operator=(const BufferView&) = delete;

  const ElementType& element() const { return element_; }
  int ndim() const { return view_.ndim; }
  py::ssize_t shape(int i) const { return view_.ndim == 0 ? 1 : view_.shape[i]; }

  std::string shape_str() const {
    std::ostringstream s;
    s << '(';
    for (int i = 0; i < view_.ndim; ++i) s << (i ? ", " : "") << view_.shape[i];
    if (view_.ndim == 1) s << ',';
    s << ')';
    return s.str();
  }

  /// Copies all elements (4 bytes each) in C order into `dst`.
  void copy_to(void* dst) const {
    if (view_.len == 0) return;  // an empty buffer's pointer may be null
    if (view_.ndim == 0) {
      std::memcpy(dst, view_.buf, static_cast<std::size_t>(view_.len));
      return;
    }
    if (is_c_contiguous()) {
      std::memcpy(dst, view_.buf, static_cast<std::size_t>(view_.len));
      return;
    }
    auto* out = static_cast<char*>(dst);
    gather(0, static_cast<const char*>(view_.buf), out);
  }

 private:
  bool is_c_contiguous() const {
    py::ssize_t expected = view_.itemsize;
    for (int i = view_.ndim - 1; i >= 0; --i) {
      if (view_.shape[i] > 1 && view_.strides[i] != expected) return false;
      expected *= view_.shape[i];
    }
    return true;
  }

  // Recursive strided gather; depth is the buffer's ndim (at most 3 here).
  void gather(int axis, const char* src, char*& out) const {
    const py::ssize_t n = view_.shape[axis];
    const py::ssize_t stride = view_.strides[axis];
    if (axis == view_.ndim - 1) {
      for (py::ssize_t i = 0; i < n; ++i) {
        std::memcpy(out, src + i * stride, static_cast<std::size_t>(view_.itemsize));
        out += view_.itemsize;
      }
      return;
    }
    for (py::ssize_t i = 0; i < n; ++i) gather(axis + 1, src + i * stride, out);
  }

  Py_buffer view_{};
  ElementType element_;
};

/// Checks the buffer's shape against (count, *item_shape) and its leading-axis
/// merges; returns the item count.
py::ssize_t check_shape(const BufferView& view, const FieldName& name,
                        std::initializer_list<py::ssize_t> item_shape, py::ssize_t count) {
  const std::vector<py::ssize_t> item(item_shape);
  const int k = static_cast<int>(item.size());
  auto expected = [&] {
    // Lists the accepted shapes, e.g. "(T, 3, 3), (3T, 3) or (9T,)".
    std::string s;
    py::ssize_t merged = 1;
    for (int j = 0; j <= k; ++j) {
      if (j > 0) merged *= item[j - 1];
      std::string shape = "(" + (merged == 1 ? std::string() : std::to_string(merged)) + "N";
      for (int a = j; a < k; ++a) shape += ", " + std::to_string(item[a]);
      shape += (j == k) ? ",)" : ")";
      s += (j == 0 ? "" : (j == k ? " or " : ", ")) + shape;
    }
    if (count >= 0) s += " with N = " + std::to_string(count);
    return s;
  };
  const int n = view.ndim();
  if (n < 1 || n > k + 1) {
    throw py::value_error(name.str() + ": shape " + view.shape_str() + " not accepted, expected " +
                          expected());
  }
  const int j = k + 1 - n;  // item axes merged into the first axis
  py::ssize_t merged = 1;
  for (int a = 0; a < j; ++a) merged *= item[a];
  for (int a = 1; a < n; ++a) {
    if (view.shape(a) != item[j + a - 1]) {
      throw py::value_error(name.str() + ": shape " + view.shape_str() +
                            " not accepted, expected " + expected());
    }
  }
  const py::ssize_t first = view.shape(0);
  if (count >= 0) {
    if (first != count * merged) {
      throw py::value_error(name.str() + ": wrong length, shape " + view.shape_str() +
                            ", expected " + expected());
    }
    return count;
  }
  if (first % merged != 0) {
    throw py::value_error(name.str() + ": wrong length, " + std::to_string(first) +
                          " is not a multiple of " + std::to_string(merged) + " (shape " +
                          view.shape_str() + ", expected " + expected() + ")");
  }
  return first / merged;
}

py::ssize_t item_size(std::initializer_list<py::ssize_t> item_shape) {
  py::ssize_t n = 1;
  for (py::ssize_t s : item_shape) n *= s;
  return n;
}

double number(py::handle item, const FieldName& name) {
  if (PyUnicode_Check(item.ptr()) || PyBytes_Check(item.ptr())) {
    throw py::type_error(name.str() + ": expected a number, got " + type_name(item));
  }
  const double v = PyFloat_AsDouble(item.ptr());
  if (v == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::type_error(name.str() + ": expected a number, got " + type_name(item));
  }
  return v;
}

/// The items of a sequence (not a string); raises TypeError otherwise.
std::vector<py::object> items(py::handle obj, const FieldName& name, const char* what) {
  if (!PySequence_Check(obj.ptr()) || PyUnicode_Check(obj.ptr()) || PyBytes_Check(obj.ptr())) {
    throw py::type_error(name.str() + ": expected " + what + ", got " + type_name(obj));
  }
  const Py_ssize_t n = PySequence_Size(obj.ptr());
  if (n < 0) {
    PyErr_Clear();
    throw py::type_error(name.str() + ": expected " + what + ", got " + type_name(obj));
  }
  std::vector<py::object> out;
  out.reserve(static_cast<std::size_t>(n));
  for (Py_ssize_t i = 0; i < n; ++i) {
    PyObject* item = PySequence_GetItem(obj.ptr(), i);
    if (!item) {
      PyErr_Clear();
      throw py::type_error(name.str() + ": item " + std::to_string(i) + " cannot be read");
    }
    out.push_back(py::reinterpret_steal<py::object>(item));
  }
  return out;
}

}  // namespace

std::size_t copy_float_buffer(py::handle obj, const FieldName& name,
                              std::initializer_list<py::ssize_t> item_shape,
                              py::ssize_t count, std::vector<float>& dst, NonFinite non_finite) {
  const BufferView view(obj, name);
  if (!view.element().is_float32()) {
    throw py::type_error(name.str() + ": expected dtype float32, got " +
                         view.element().describe());
  }
  const py::ssize_t n = check_shape(view, name, item_shape, count);
  const py::ssize_t per_item = item_size(item_shape);
  dst.resize(static_cast<std::size_t>(n * per_item));
  view.copy_to(dst.data());
  for (std::size_t i = 0; i < dst.size() && non_finite == NonFinite::Reject; ++i) {
    if (!std::isfinite(dst[i])) {
      throw py::value_error(name.str() + ": value " + std::to_string(i % per_item) + " of item " +
                            std::to_string(i / per_item) + " is " +
                            (std::isnan(dst[i]) ? "NaN" : "infinite"));
    }
  }
  return static_cast<std::size_t>(n);
}

std::size_t copy_index_buffer(py::handle obj, const FieldName& name,
                              std::initializer_list<py::ssize_t> item_shape,
                              py::ssize_t count, std::uint64_t limit,
                              std::vector<std::uint32_t>& dst) {
  const BufferView view(obj, name);
  const bool is_signed = view.element().is_int32();
  if (!is_signed && !view.element().is_uint32()) {
    throw py::type_error(name.str() + ": expected dtype int32 or uint32, got " +
                         view.element().describe());
  }
  const py::ssize_t n = check_shape(view, name, item_shape, count);
  const py::ssize_t per_item = item_size(item_shape);
  dst.resize(static_cast<std::size_t>(n * per_item));
  view.copy_to(dst.data());
  for (std::size_t i = 0; i < dst.size(); ++i) {
    const std::uint32_t v = dst[i];
    if (is_signed && static_cast<std::int32_t>(v) < 0) {
      throw py::value_error(name.str() + ": index " + std::to_string(static_cast<std::int32_t>(v)) +
                            " at item " + std::to_string(i / per_item) + " is negative");
    }
    if (limit != 0 && v >= limit) {
      throw py::value_error(name.str() + ": index " + std::to_string(v) + " at item " +
                            std::to_string(i / per_item) + " is out of range (must be < " +
                            std::to_string(limit) + ")");
    }
  }
  return static_cast<std::size_t>(n);
}

std::vector<std::uint32_t> to_index_list(py::handle obj, const FieldName& name,
                                         std::uint64_t limit) {
  std::vector<std::uint32_t> out;
  for (const py::object& item : items(obj, name, "a sequence of indices")) {
    if (!PyLong_Check(item.ptr()) && !PyIndex_Check(item.ptr())) {
      throw py::type_error(name.str() + ": expected integer indices, got " + type_name(item));
    }
    const long long v = PyLong_AsLongLong(item.ptr());
    if (v == -1 && PyErr_Occurred()) {
      PyErr_Clear();
      throw py::value_error(name.str() + ": index does not fit in 64 bits");
    }
    if (v < 0 || static_cast<std::uint64_t>(v) >= limit) {
      throw py::value_error(name.str() + ": index " + std::to_string(v) + " at position " +
                            std::to_string(out.size()) + " is out of range (must be in [0, " +
                            std::to_string(limit) + "))");
    }
    out.push_back(static_cast<std::uint32_t>(v));
  }
  return out;
}

Matrix4d to_matrix(py::handle obj, const FieldName& name) {
  const char* what = "a 4x4 matrix (4 rows of 4 numbers, or 16 numbers)";
  const std::vector<py::object> rows = items(obj, name, what);
  Matrix4d m{};
  if (rows.size() == 16) {
    for (int i = 0; i < 16; ++i) m[i] = number(rows[i], name);
  } else if (rows.size() == 4) {
    for (int r = 0; r < 4; ++r) {
      const std::vector<py::object> row = items(rows[r], name, what);
      if (row.size() != 4) {
        throw py::value_error(name.str() + ": expected a 4x4 matrix, row " + std::to_string(r) +
                              " has " + std::to_string(row.size()) + " entries");
      }
      for (int c = 0; c < 4; ++c) m[4 * r + c] = number(row[c], name);
    }
  } else {
    throw py::value_error(name.str() + ": expected a 4x4 matrix, got " +
                          std::to_string(rows.size()) + " rows");
  }
  for (int i = 0; i < 16; ++i) {
    if (!std::isfinite(m[i])) {
      throw py::value_error(name.str() + ": matrix entry (" + std::to_string(i / 4) + ", " +
                            std::to_string(i % 4) + ") is not finite");
    }
  }
  if (!is_affine_matrix(m)) throw py::value_error(name.str() + ": not an affine transform (last row must be 0 0 0 1)");
  return m;
}

Color3 to_color(py::handle obj, const FieldName& name, bool allow_negative) {
  const std::vector<py::object> c = items(obj, name, "an RGB triple of numbers");
  if (c.size() != 3) {
    throw py::value_error(name.str() + ": expected 3 components (r, g, b), got " +
                          std::to_string(c.size()));
  }
  float v[3];
  for (int i = 0; i < 3; ++i) {
    const double x = number(c[i], name);
    if (!std::isfinite(x)) throw py::value_error(name.str() + ": component " + std::to_string(i) + " is not finite");
    // Far above any real colour, power or emission, and low enough that light summed
    // over bounces and samples stays within float's range.
    constexpr double kMaxComponent = 1e15;
    if (std::abs(x) > kMaxComponent) {
      std::ostringstream m;
      m << name.str() << ": component " << i << " (" << x << ") is above " << kMaxComponent;
      throw py::value_error(m.str());
    }
    if (!allow_negative && x < 0) {
      throw py::value_error(name.str() + ": component " + std::to_string(i) + " is negative (" +
                            std::to_string(x) + ")");
    }
    v[i] = static_cast<float>(x);
  }
  return {v[0], v[1], v[2]};
}

std::int64_t to_int(const Integer& v, const FieldName& name, std::int64_t min, std::int64_t max) {
  if (!v.fits || v.value < min || v.value > max) {
    throw py::value_error(name.str() + ": must be an integer in [" + std::to_string(min) + ", " +
                          std::to_string(max) + "], got " + (v.fits ? std::to_string(v.value) : "one beyond 64 bits"));
  }
  return v.value;
}

double to_finite(py::handle obj, const FieldName& name, double min, double max) {
  const double v = number(obj, name);
  if (!std::isfinite(v)) throw py::value_error(name.str() + ": must be finite");
  if (v < min || v > max) {
    std::ostringstream s;
    s << name.str() << ": " << v << " is out of range [" << min << ", " << max << "]";
    throw py::value_error(s.str());
  }
  return v;
}

}  // namespace strata::bindings
