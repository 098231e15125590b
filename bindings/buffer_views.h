// Conversion of Python buffers (numpy arrays, array.array, memoryview) and small
// Python values (matrices, colours, enum strings) into the core's plain types, with
// strict validation. Every failure raises TypeError or ValueError with a message that
// names the record (mesh, object, light ...) and the field, so the add-on can show it
// to the user unchanged.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "strata/scene/scene_desc.h"

namespace strata::bindings {

namespace py = pybind11;

/// Names a field in messages: "mesh 'Cube': positions".
struct FieldName {
  std::string_view kind;   ///< "mesh", "object", "light", "material", "camera", ...
  std::string_view owner;  ///< the record's name (may be empty for singletons)
  std::string_view field;

  std::string str() const;
};

/// Copies a float32 buffer into `dst` (one memcpy when contiguous, a strided gather
/// otherwise). `item_shape` is the shape of one item (e.g. {3} for a position,
/// {3, 3} for a triangle's corner normals); accepted buffer shapes are
/// (count, *item_shape) and every form that merges leading axes of it, down to flat.
/// `count < 0` derives the item count from the buffer's size. Rejects NaN and Inf
/// unless `non_finite` is Keep (data the core repairs and reports, e.g. positions).
/// Returns the item count.
enum class NonFinite { Reject, Keep };
std::size_t copy_float_buffer(py::handle obj, const FieldName& name,
                              std::initializer_list<py::ssize_t> item_shape,
                              py::ssize_t count, std::vector<float>& dst,
                              NonFinite non_finite = NonFinite::Reject);

/// As copy_float_buffer, for int32 (checked non-negative) or uint32 indices. Values
/// must be below `limit` when `limit` is non-zero.
std::size_t copy_index_buffer(py::handle obj, const FieldName& name,
                              std::initializer_list<py::ssize_t> item_shape,
                              py::ssize_t count, std::uint64_t limit,
                              std::vector<std::uint32_t>& dst);

/// A short sequence of Python ints (or numpy integers), each in [0, limit).
std::vector<std::uint32_t> to_index_list(py::handle obj, const FieldName& name,
                                         std::uint64_t limit);

/// A 4x4 matrix from a sequence of 4 rows of 4 numbers (tuple of tuples, list,
/// numpy array, mathutils.Matrix) or a flat sequence of 16 numbers; row-major.
Matrix4d to_matrix(py::handle obj, const FieldName& name);

/// An RGB triple of finite numbers (tuple, list, mathutils.Color, numpy array).
/// `allow_negative = false` rejects negative components.
Color3 to_color(py::handle obj, const FieldName& name, bool allow_negative);

/// A finite double; `min`/`max` are inclusive bounds.
double to_finite(py::handle obj, const FieldName& name, double min, double max);

/// A Python int of any size as a binding argument: pybind11's own int conversion
/// rejects one out of the C type's range with "incompatible function arguments",
/// which names neither the field nor the range. to_int() checks it with both.
struct Integer {
  std::int64_t value = 0;
  bool fits = true;  ///< false: beyond int64 (value is then 0)
  Integer() = default;
  Integer(std::int64_t v) : value(v) {}  // NOLINT: defaults in bindings are plain ints
};

/// `v` as an int in [min, max]; ValueError naming the field and the range otherwise.
std::int64_t to_int(const Integer& v, const FieldName& name, std::int64_t min, std::int64_t max);

/// Looks `value` up in `table`; raises ValueError listing the accepted strings.
template <typename Enum>
Enum to_enum(const std::string& value, const FieldName& name,
             std::initializer_list<std::pair<std::string_view, Enum>> table) {
  for (const auto& [key, e] : table) {
    if (key == value) return e;
  }
  std::string accepted;
  for (const auto& entry : table) {
    accepted += (accepted.empty() ? "'" : ", '") + std::string(entry.first) + "'";
  }
  throw py::value_error(name.str() + ": unknown value '" + value + "' (expected one of " +
                        accepted + ")");
}

}  // namespace strata::bindings

namespace pybind11::detail {

/// Loads any Python int (or object with __index__, such as a numpy integer; not a
/// float or a bool-like string) into strata::bindings::Integer, recording overflow.
template <>
struct type_caster<strata::bindings::Integer> {
  PYBIND11_TYPE_CASTER(strata::bindings::Integer, const_name("int"));

  bool load(handle src, bool) {
    if (!src || PyFloat_Check(src.ptr()) || !PyIndex_Check(src.ptr())) return false;
    object index = reinterpret_steal<object>(PyNumber_Index(src.ptr()));
    if (!index) {
      PyErr_Clear();
      return false;
    }
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
    if (v == -1 && PyErr_Occurred()) {
      PyErr_Clear();
      return false;
    }
    value.value = overflow ? 0 : v;
    value.fits = overflow == 0;
    return true;
  }

  static handle cast(const strata::bindings::Integer& v, return_value_policy, handle) {
    return PyLong_FromLongLong(v.value);
  }
};

}  // namespace pybind11::detail
