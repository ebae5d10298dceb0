// The little of HDF5's C API that the dataset reader and writer share: an owning handle, a scope
// that keeps HDF5 from printing its error stack to stderr, and the stack's deepest message for
// our own exceptions.
//
// Why the C API and not H5Cpp.h: the C API reports every failure as a return value, so each call
// site can throw hoil::file_error naming the group or dataset it was working on; the C++ API
// throws its own H5::Exception (not a std::exception) with HDF5's wording, which we would catch
// and re-word at every call anyway. It also keeps users to one library (hdf5::hdf5): the C++
// wrapper is a separate library that parallel HDF5 builds do not provide.
#pragma once

#include <hdf5.h>

#include <cstddef>
#include <string>
#include <utility>

namespace hoil::data::hdf5 {

// Owns one HDF5 identifier and closes it with the function matching its kind.
class Handle {
public:
  using Closer = herr_t (*)(hid_t);

  Handle() noexcept = default;
  Handle(hid_t id, Closer closer) noexcept : id_(id), closer_(closer) {}
  Handle(Handle&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      close();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { close(); }

  [[nodiscard]] hid_t get() const noexcept { return id_; }
  [[nodiscard]] bool valid() const noexcept { return id_ >= 0; }

  // Closes now; false if HDF5 reports an error (for a file: its last writes failed).
  bool close() noexcept {
    if (id_ < 0) return true;
    const herr_t status = closer_(std::exchange(id_, H5I_INVALID_HID));
    return status >= 0;
  }

private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

inline Handle file(hid_t id) noexcept { return {id, H5Fclose}; }
inline Handle group(hid_t id) noexcept { return {id, H5Gclose}; }
inline Handle dataset(hid_t id) noexcept { return {id, H5Dclose}; }
inline Handle dataspace(hid_t id) noexcept { return {id, H5Sclose}; }
inline Handle datatype(hid_t id) noexcept { return {id, H5Tclose}; }
inline Handle attribute(hid_t id) noexcept { return {id, H5Aclose}; }
inline Handle property_list(hid_t id) noexcept { return {id, H5Pclose}; }

// While alive, HDF5 does not print its error stack on a failed call (this thread's setting,
// restored on exit, so a user who turned printing on keeps it). Failures are reported through
// our exceptions instead, with the stack's message from last_error().
class QuietErrors {
public:
  QuietErrors() noexcept {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }

private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

// The innermost description on this thread's HDF5 error stack (the one nearest the cause, such
// as "truncated file: eof = ..."), then clears the stack. Empty when the stack is.
inline std::string last_error() {
  std::string innermost;
  const auto keep = [](unsigned, const H5E_error2_t* entry, void* out) -> herr_t {
    if (entry->desc != nullptr && *entry->desc != '\0') *static_cast<std::string*>(out) = entry->desc;
    return 0;
  };
  // Walking downward visits the API call first and the deepest cause last.
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, keep, &innermost);
  H5Eclear2(H5E_DEFAULT);
  return innermost;
}

// The bool type h5py writes for numpy's bool_ (an 8-bit enum FALSE = 0, TRUE = 1), so that h5py
// and Minari read terminations and truncations back as booleans.
inline Handle bool_type() {
  Handle type = datatype(H5Tenum_create(H5T_NATIVE_INT8));
  if (!type.valid()) return type;
  const signed char no = 0;
  const signed char yes = 1;
  if (H5Tenum_insert(type.get(), "FALSE", &no) < 0 || H5Tenum_insert(type.get(), "TRUE", &yes) < 0) {
    return {};
  }
  return type;
}

// A fixed-length UTF-8 string type of `bytes` bytes (at least 1: HDF5 refuses size 0), padded
// with NULs. Fixed-length rather than variable-length so that attribute text lives in the object
// header with the rest of the metadata instead of a separate heap.
inline Handle string_type(std::size_t bytes) {
  Handle type = datatype(H5Tcopy(H5T_C_S1));
  if (!type.valid()) return type;
  if (H5Tset_size(type.get(), bytes == 0 ? 1 : bytes) < 0 || H5Tset_strpad(type.get(), H5T_STR_NULLPAD) < 0 ||
      H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0) {
    return {};
  }
  return type;
}

}  // namespace hoil::data::hdf5
