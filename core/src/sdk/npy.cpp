// NumPy .npy reader and writer (format version 1.0 and 2.0 headers).
#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/row_matrix.h>

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string_view>

namespace pipeline {
inline namespace v0 {
namespace io {
namespace {

std::string npy_bytes(const double* data, size_t rows, size_t cols, bool one_dimensional) {
  std::string shape = one_dimensional ? fmt::format("({},)", rows) : fmt::format("({}, {})", rows, cols);
  std::string header = fmt::format("{{'descr': '<f8', 'fortran_order': False, 'shape': {}, }}", shape);
  // Magic (6) + version (2) + header length (2) + header + '\n' is padded to 64 bytes.
  size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  uint16_t len = static_cast<uint16_t>(header.size());
  out.push_back(static_cast<char>(len & 0xff));
  out.push_back(static_cast<char>(len >> 8));
  out += header;
  out.append(reinterpret_cast<const char*>(data), rows * cols * sizeof(double));
  return out;
}

// The file's bytes: memory-mapped when it is a regular file, so converting them into the matrix
// is the only copy reading makes; read whole otherwise (a pipe, an empty file). Value files are
// written aside and renamed into place, never truncated under a reader's map.
class FileBytes {
 public:
  explicit FileBytes(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    struct stat st {};
    if (fd >= 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      void* map = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (map != MAP_FAILED) {
        map_ = map;
        view_ = std::string_view(static_cast<const char*>(map), static_cast<size_t>(st.st_size));
      }
    }
    if (fd >= 0) ::close(fd);
    if (!map_) {
      read_ = read_file(path);  // names the file when it is missing, a directory or unreadable
      view_ = read_;
    }
  }
  ~FileBytes() {
    if (map_) ::munmap(map_, view_.size());
  }
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  std::string_view bytes() const { return view_; }

 private:
  void* map_ = nullptr;
  std::string read_;
  std::string_view view_;
};

// Converts straight from the file's bytes into the matrix. Eigen's assignment from a map of the
// file's order copies linearly when the orders agree and transposes block-wise when they do not;
// a misaligned buffer (possible in a hand-made file) takes the element-wise path instead.
template <class T, class M>
void fill(const char* bytes, bool fortran, M& out) {
  const Eigen::Index rows = out.rows(), cols = out.cols();
  if (rows == 0 || cols == 0) return;  // else a (10^12, 0) array loops over its empty rows
  if (reinterpret_cast<uintptr_t>(bytes) % alignof(T) == 0) {
    const T* data = reinterpret_cast<const T*>(bytes);
    if (fortran)
      out = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>>(data, rows, cols).template cast<double>();
    else
      out = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(data, rows, cols).template cast<double>();
    return;
  }
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c) {
      T value;
      const Eigen::Index i = fortran ? c * rows + r : r * cols + c;
      std::memcpy(&value, bytes + static_cast<size_t>(i) * sizeof(T), sizeof(T));
      out(r, c) = static_cast<double>(value);
    }
}

}  // namespace

void write_npy(const std::filesystem::path& path, const Eigen::MatrixXd& m) {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = m;
  write_file_atomic(path, npy_bytes(row_major.data(), static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols()), false));
}

void write_npy_rows(const std::filesystem::path& path, const RowMatrix& m) {
  write_file_atomic(path, npy_bytes(m.data(), static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols()), false));
}

void write_npy_vector(const std::filesystem::path& path, const Eigen::VectorXd& v) {
  write_file_atomic(path, npy_bytes(v.data(), static_cast<size_t>(v.size()), 1, true));
}

namespace {

template <class M>
M read_npy_as(const std::filesystem::path& path) {
  const FileBytes file(path);
  const std::string_view bytes = file.bytes();
  auto fail = [&](const std::string& why) { return Error(fmt::format("{}: not a readable .npy file: {}", path.string(), why)); };
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) throw fail("missing the \\x93NUMPY magic");
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw fail("truncated header");
    header_len = 0;
    for (int i = 0; i < 4; ++i) header_len |= static_cast<size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    offset = 12;
  } else {
    throw fail(fmt::format("format version {} is not supported (1, 2 and 3 are)", major));
  }
  if (bytes.size() < offset + header_len) throw fail("truncated header");
  const std::string header(bytes.substr(offset, header_len));
  // Compiled once: compiling them was most of the time reading a small array took (every cache
  // hit reads its payloads).
  static const std::regex descr("'descr'\\s*:\\s*'([<>|=]?)([a-z])(\\d+)'"), fortran_order("'fortran_order'\\s*:\\s*True"),
      shape_of("'shape'\\s*:\\s*\\(([^)]*)\\)");
  std::smatch m;
  if (!std::regex_search(header, m, descr)) throw fail("no 'descr' in header");
  const std::string endian = m[1], kind = m[2];
  const std::string width_text = m[3];
  int width = 0;
  if (std::from_chars(width_text.data(), width_text.data() + width_text.size(), width).ec != std::errc() || width > 16)
    throw fail(fmt::format("dtype width '{}' is not a number of bytes", width_text));
  if (endian == ">") throw fail("big-endian data is not supported");
  const bool fortran = std::regex_search(header, fortran_order);
  if (!std::regex_search(header, m, shape_of)) throw fail("no 'shape' in header");
  std::vector<size_t> shape;
  std::stringstream dims(m[1].str());
  for (std::string dim; std::getline(dims, dim, ',');) {
    dim.erase(0, dim.find_first_not_of(" \t"));
    dim.erase(dim.find_last_not_of(" \t") + 1);
    if (dim.empty()) continue;
    size_t n = 0;
    const auto [end, ec] = std::from_chars(dim.data(), dim.data() + dim.size(), n);
    if (ec != std::errc() || end != dim.data() + dim.size()) throw fail(fmt::format("shape entry '{}' is not a size", dim));
    shape.push_back(n);
  }
  if (shape.size() > 2) throw fail(fmt::format("{} dimensions; only 1-D and 2-D arrays are supported", shape.size()));
  for (size_t n : shape)
    if (n > static_cast<size_t>(std::numeric_limits<Eigen::Index>::max()))
      throw fail(fmt::format("shape entry {} is larger than a matrix can index", n));
  const size_t rows = shape.empty() ? 1 : shape[0];
  const size_t cols = shape.size() == 2 ? shape[1] : 1;
  const char* data = bytes.data() + offset + header_len;
  const size_t available = bytes.size() - offset - header_len;
  // The shape is checked against the bytes present before anything is allocated for it; the
  // divisions keep a product that would overflow from passing the check.
  const size_t element_capacity = available / static_cast<size_t>(std::max(width, 1));
  if (cols != 0 && rows > element_capacity / cols)
    throw fail(fmt::format("truncated data: {} bytes for a {} x {} array of {} bytes each", available, rows, cols, width));
  const size_t count = rows * cols;
  if (available < count * static_cast<size_t>(width))
    throw fail(fmt::format("truncated data: {} bytes for {} elements of {} bytes", available, count, width));
  M out(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  if (kind == "f" && width == 8) fill<double>(data, fortran, out);
  else if (kind == "f" && width == 4) fill<float>(data, fortran, out);
  else if (kind == "i" && width == 8) fill<int64_t>(data, fortran, out);
  else if (kind == "i" && width == 4) fill<int32_t>(data, fortran, out);
  else if ((kind == "u" || kind == "b") && width == 1) fill<uint8_t>(data, fortran, out);
  else throw fail(fmt::format("dtype {}{} is not supported (f8, f4, i8, i4, u1, b1 are)", kind, width));
  return out;
}

}  // namespace

Eigen::MatrixXd read_npy(const std::filesystem::path& path) { return read_npy_as<Eigen::MatrixXd>(path); }
RowMatrix read_npy_rows(const std::filesystem::path& path) { return read_npy_as<RowMatrix>(path); }

}  // namespace io
}  // namespace v0
}  // namespace pipeline
