// CSV and .npy reading for the tabular forest commands.

#include "table_io.hpp"

#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "handseg/core/atomic_file.hpp"
#include "handseg/core/error.hpp"

namespace handseg::cli {
namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

// A cell as an error message may show it: bytes that are not printable ASCII as \xNN, at most
// 40 characters, so that a binary file does not write control bytes to the terminal.
std::string printable(const std::string& cell) {
  std::string out;
  for (std::size_t i = 0; i < cell.size() && out.size() < 40; ++i) {
    const auto c = static_cast<unsigned char>(cell[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out.size() < 40 ? out : out + "...";
}

// A non-negative decimal integer of a .npy header, with overflow checked.
std::size_t parse_count(std::string text, const std::string& path, const char* field) {
  while (!text.empty() && text.front() == ' ') text.erase(text.begin());
  while (!text.empty() && text.back() == ' ') text.pop_back();
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    detail::fail(path, ": .npy header: ", field, " '", printable(text),
                 "' is not a non-negative integer");
  std::size_t v = 0;
  for (char c : text)
    if (__builtin_mul_overflow(v, std::size_t{10}, &v) ||
        __builtin_add_overflow(v, static_cast<std::size_t>(c - '0'), &v))
      detail::fail(path, ": .npy header: ", field, " ", text, " is too large");
  return v;
}

double parse_number(const std::string& cell, const std::string& path, std::size_t line,
                    std::size_t column) {
  const char* begin = cell.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  const bool converted = end != begin;  // before the trailing blanks are skipped: " " is no number
  while (end && (*end == ' ' || *end == '\t')) ++end;
  if (!converted || *end != '\0')
    detail::fail(path, ": line ", line, ", column ", column + 1, ": '", printable(cell),
                 "' is not a number");
  return v;
}

std::uint8_t to_label(double v, const std::string& where) {
  if (v != 0.0 && v != 1.0) detail::fail(where, ": label ", v, " is not 0 or 1");
  return static_cast<std::uint8_t>(v);
}

}  // namespace

Table read_csv(const std::string& path, const std::string& label_column) {
  std::ifstream in(path);
  if (!in) detail::fail(path, ": cannot open the CSV file");
  std::string line;
  if (!std::getline(in, line)) detail::fail(path, ": the file is empty (a header row is needed)");
  const std::vector<std::string> header = split_csv_line(line);
  std::ptrdiff_t label_index = -1;
  for (std::size_t c = 0; c < header.size(); ++c)
    if (!label_column.empty() && header[c] == label_column)
      label_index = static_cast<std::ptrdiff_t>(c);
  if (!label_column.empty() && label_index < 0)
    detail::fail(path, ": no column is named '", label_column, "'");
  Table t;
  for (std::size_t c = 0; c < header.size(); ++c)
    if (static_cast<std::ptrdiff_t>(c) != label_index) t.names.push_back(header[c]);
  std::vector<std::vector<float>> columns(t.names.size());
  std::size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = split_csv_line(line);
    if (cells.size() != header.size())
      detail::fail(path, ": line ", line_number, " has ", cells.size(), " cells, the header has ",
                   header.size());
    std::size_t out = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const double v = parse_number(cells[c], path, line_number, c);
      if (static_cast<std::ptrdiff_t>(c) == label_index)
        t.labels.push_back(to_label(v, path + ": line " + std::to_string(line_number)));
      else
        columns[out++].push_back(static_cast<float>(v));
    }
  }
  const std::size_t rows = columns.empty() ? t.labels.size() : columns[0].size();
  if (rows == 0) detail::fail(path, ": no data rows after the header");
  t.values = FeatureMatrix(rows, t.names.size());
  for (std::size_t c = 0; c < columns.size(); ++c)
    std::copy(columns[c].begin(), columns[c].end(), t.values.column(c));
  return t;
}

NpyInfo read_npy_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::fail(path, ": cannot open the .npy file");
  in.seekg(0, std::ios::end);
  const auto file_size = static_cast<std::size_t>(in.tellg());
  in.seekg(0);
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0)
    detail::fail(path, ": not a NumPy .npy file");
  if (magic[6] < 1 || magic[6] > 3)
    detail::fail(path, ": .npy format version ", int(magic[6]), " is not 1, 2 or 3");
  std::size_t header_length = 0;
  unsigned char b[4] = {0, 0, 0, 0};
  const std::streamsize length_bytes = magic[6] == 1 ? 2 : 4;
  if (!in.read(reinterpret_cast<char*>(b), length_bytes))
    detail::fail(path, ": truncated .npy header");
  header_length = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<std::size_t>(b[3]) << 24);
  // NumPy writes headers of a few hundred bytes; a larger length is a damaged file, not a reason
  // to allocate gigabytes.
  constexpr std::size_t kMaxHeader = 1 << 16;
  if (header_length > kMaxHeader ||
      header_length > file_size - 8 - static_cast<std::size_t>(length_bytes))
    detail::fail(path, ": .npy header length ", header_length, " is larger than ",
                 header_length > kMaxHeader ? "64 KiB" : "the file");
  std::string header(header_length, ' ');
  if (!in.read(&header[0], static_cast<std::streamsize>(header_length)))
    detail::fail(path, ": truncated .npy header");
  NpyInfo info;
  info.data_offset = static_cast<std::size_t>(in.tellg());
  auto value_of = [&](const std::string& key) {
    const auto at = header.find("'" + key + "'");
    if (at == std::string::npos) detail::fail(path, ": .npy header has no '", key, "'");
    return header.substr(header.find(':', at) + 1);
  };
  const std::string descr = value_of("descr");
  const auto quote = descr.find('\'');
  const auto end_quote =
      quote == std::string::npos ? std::string::npos : descr.find('\'', quote + 1);
  if (end_quote == std::string::npos)
    detail::fail(path, ": .npy header: 'descr' is not a quoted type");
  const std::string type = descr.substr(quote + 1, end_quote - quote - 1);
  if (type.size() < 3 || (type[0] != '<' && type[0] != '|'))
    detail::fail(path, ": .npy type '", printable(type), "' is not little-endian");
  info.type = type[1];
  info.item = type.size() <= 4 ? parse_count(type.substr(2), path, "the item size") : 0;
  const bool known = (info.type == 'f' && (info.item == 4 || info.item == 8)) ||
                     ((info.type == 'i' || info.type == 'u') &&
                      (info.item == 1 || info.item == 2 || info.item == 4 || info.item == 8)) ||
                     (info.type == 'b' && info.item == 1);
  if (!known)
    detail::fail(path, ": .npy type '", printable(type),
                 "' is not supported (use float32, float64 or integers)");
  if (info.type == 'b') info.type = 'u';
  info.fortran = value_of("fortran_order").find("True") < value_of("fortran_order").find(',');
  const std::string shape_text = value_of("shape");
  const auto open = shape_text.find('('), close = shape_text.find(')');
  if (open == std::string::npos || close == std::string::npos || close < open)
    detail::fail(path, ": .npy header: 'shape' is not a tuple");
  const std::string dims = shape_text.substr(open + 1, close - open - 1);
  std::vector<std::size_t> shape;
  std::istringstream dims_in(dims);
  std::string dim;
  while (std::getline(dims_in, dim, ','))
    if (dim.find_first_not_of(' ') != std::string::npos)
      shape.push_back(parse_count(dim, path, "a shape dimension"));
  if (shape.empty() || shape.size() > 2)
    detail::fail(path, ": .npy must hold a vector or a matrix");
  info.rows = shape[0];
  info.cols = shape.size() == 2 ? shape[1] : 1;
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(info.rows, info.cols, &bytes) ||
      __builtin_mul_overflow(bytes, info.item, &bytes) || file_size < info.data_offset ||
      bytes > file_size - info.data_offset)
    detail::fail(path, ": truncated: ", info.rows, "x", info.cols, " values of ", info.item,
                 " bytes announced, the file is ", file_size, " bytes");
  return info;
}

namespace {

// Reads rows [first, first + count) as floats, row-major into `out` (float32 C-order files are
// copied as they are; other types are converted value by value).
void read_npy_rows(std::ifstream& in, const NpyInfo& info, std::size_t first, std::size_t count,
                   std::vector<float>& out, const std::string& path) {
  out.resize(count * info.cols);
  auto convert = [&](const char* raw) -> float {
    switch (info.type) {
      case 'f': {
        if (info.item == 4) {
          float v;
          std::memcpy(&v, raw, 4);
          return v;
        }
        double v;
        std::memcpy(&v, raw, 8);
        return static_cast<float>(v);
      }
      case 'i': {
        std::int64_t v = 0;
        std::memcpy(&v, raw, info.item);
        const int shift = static_cast<int>(64 - 8 * info.item);
        return static_cast<float>((v << shift) >> shift);
      }
      default: {
        std::uint64_t v = 0;
        std::memcpy(&v, raw, info.item);
        return static_cast<float>(v);
      }
    }
  };
  if (!info.fortran) {
    in.seekg(static_cast<std::streamoff>(info.data_offset + first * info.cols * info.item));
    if (info.type == 'f' && info.item == 4) {
      if (!in.read(reinterpret_cast<char*>(out.data()),
                   static_cast<std::streamsize>(out.size() * 4)))
        detail::fail(path, ": read error");
      return;
    }
    std::vector<char> buffer(count * info.cols * info.item);
    if (!in.read(buffer.data(), static_cast<std::streamsize>(buffer.size())))
      detail::fail(path, ": read error");
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = convert(buffer.data() + i * info.item);
  } else {
    std::vector<char> buffer(count * info.item);
    for (std::size_t c = 0; c < info.cols; ++c) {
      in.seekg(static_cast<std::streamoff>(info.data_offset + (c * info.rows + first) * info.item));
      if (!in.read(buffer.data(), static_cast<std::streamsize>(buffer.size())))
        detail::fail(path, ": read error");
      for (std::size_t r = 0; r < count; ++r)
        out[r * info.cols + c] = convert(buffer.data() + r * info.item);
    }
  }
}

void check_finite(const float* row_major, std::size_t size, std::size_t cols, std::size_t first_row,
                  const std::string& path, int threads = 1) {
  // One pass without a branch first (the error is rare), on the bits: a float is not finite
  // when its exponent is all ones. The compiler vectorises this; std::isfinite it did not, and
  // the check was a tenth of `forest predict`.
  // Large blocks are split over the cores: the check reads the whole table once.
  std::atomic<std::uint32_t> not_finite{0};
  auto scan = [&](std::size_t begin, std::size_t end) {
    std::uint32_t found = 0;
    for (std::size_t i = begin; i < end; ++i) {
      std::uint32_t bits;
      std::memcpy(&bits, row_major + i, sizeof bits);
      found |= static_cast<std::uint32_t>((bits & 0x7f800000u) == 0x7f800000u);
    }
    not_finite |= found;
  };
  if (size < (std::size_t{1} << 20))
    scan(0, size);
  else
    parallel_ranges(size, threads, scan);
  if (!not_finite) return;
  for (std::size_t i = 0; i < size; ++i)
    if (!std::isfinite(row_major[i]))
      detail::fail(path, ": value at row ", first_row + i / cols, ", column ", i % cols, " is ",
                   row_major[i], " (values must be finite)");
}
void check_finite(const std::vector<float>& row_major, std::size_t cols, std::size_t first_row,
                  const std::string& path) {
  check_finite(row_major.data(), row_major.size(), cols, first_row, path);
}

// A file mapped read-only into memory; empty when mapping fails (the caller then reads it).
// The caller populates the part it is about to read and releases it after: mapping the page
// cache's pages a chunk at a time is cheaper than a fault per page, much cheaper than copying
// them into fresh memory, and keeps the resident size to a chunk for files of many gigabytes.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && st.st_size > 0) {
      size_ = static_cast<std::size_t>(st.st_size);
      void* at = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
      data_ = at == MAP_FAILED ? nullptr : static_cast<const char*>(at);
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<char*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  /// Maps bytes [begin, end) now, where the kernel can (MADV_POPULATE_READ, Linux 5.14).
  void populate(std::size_t begin, std::size_t end) const {
#ifdef MADV_POPULATE_READ
    advise(begin, end, MADV_POPULATE_READ);
#else
    (void)begin;
    (void)end;
#endif
  }
  /// Drops the mapping of bytes [begin, end) (the file stays in the page cache).
  void release(std::size_t begin, std::size_t end) const {
    advise(begin, end, MADV_DONTNEED);
  }
  const char* data() const {
    return data_;
  }
  std::size_t size() const {
    return size_;
  }

 private:
  void advise(std::size_t begin, std::size_t end, int advice) const {
    const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    begin = begin / page * page;
    end = std::min(end, size_);
    if (data_ && begin < end)
      ::madvise(const_cast<char*>(data_) + begin, end - begin,
                advice);  // advice: failure is harmless
  }

  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace

FeatureMatrix read_npy(const std::string& path) {
  const NpyInfo info = read_npy_header(path);
  std::ifstream in(path, std::ios::binary);
  std::vector<float> rows;
  read_npy_rows(in, info, 0, info.rows, rows, path);
  FeatureMatrix m(info.rows, info.cols);
  for (std::size_t r = 0; r < info.rows; ++r)
    for (std::size_t c = 0; c < info.cols; ++c) m.column(c)[r] = rows[r * info.cols + c];
  return m;
}

void for_npy_chunks(const std::string& path, std::size_t chunk_rows,
                    const std::function<void(std::size_t, std::size_t, const float*)>& each,
                    int threads, bool check_values) {
  const NpyInfo info = read_npy_header(path);
  // float32 in C order is used where it lies in the mapped file: no copy.
  if (info.type == 'f' && info.item == 4 && !info.fortran &&
      info.data_offset % alignof(float) == 0) {
    const MappedFile file(path);
    if (file.data() && file.size() >= info.data_offset + info.rows * info.cols * 4) {
      const auto* values = reinterpret_cast<const float*>(file.data() + info.data_offset);
      for (std::size_t first = 0; first < info.rows; first += chunk_rows) {
        const std::size_t count = std::min(chunk_rows, info.rows - first);
        const std::size_t begin = info.data_offset + first * info.cols * 4,
                          end = begin + count * info.cols * 4;
        file.populate(begin, end);
        const float* rows = values + first * info.cols;
        if (check_values) check_finite(rows, count * info.cols, info.cols, first, path, threads);
        each(first, count, rows);
        file.release(begin, end);
      }
      return;
    }
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<float> block;
  for (std::size_t first = 0; first < info.rows; first += chunk_rows) {
    const std::size_t count = std::min(chunk_rows, info.rows - first);
    read_npy_rows(in, info, first, count, block, path);
    if (check_values) check_finite(block.data(), block.size(), info.cols, first, path, threads);
    each(first, count, block.data());
  }
}

BinnedMatrix read_npy_binned(const std::string& path, const BinningParameters& binning,
                             int threads) {
  const NpyInfo info = read_npy_header(path);
  if (info.rows == 0 || info.cols == 0) detail::fail(path, ": the matrix is empty");
  std::ifstream in(path, std::ios::binary);
  // Quantile edges from a subsample of rows: read one by one when sparse, else in one pass.
  const std::vector<std::size_t> rows = subsample_rows(info.rows, binning.subsample, binning.seed);
  FeatureMatrix sample(rows.size(), info.cols);
  std::vector<float> block;
  constexpr std::size_t chunk = 1 << 15;
  if (rows.size() * 16 < info.rows) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      read_npy_rows(in, info, rows[i], 1, block, path);
      check_finite(block, info.cols, rows[i], path);
      for (std::size_t c = 0; c < info.cols; ++c) sample.column(c)[i] = block[c];
    }
  } else {
    std::size_t next = 0;
    // Only the sampled rows are checked here (quantiles of a NaN are undefined); the binning
    // pass below checks every value.
    for_npy_chunks(
        path, chunk,
        [&](std::size_t first, std::size_t count, const float* block) {
          std::size_t stop = next;
          while (stop < rows.size() && rows[stop] < first + count) ++stop;
          for (std::size_t i = next; i < stop; ++i)
            check_finite(block + (rows[i] - first) * info.cols, info.cols, info.cols, rows[i],
                         path);
          // Transposed in tiles of 64 rows, which stay in cache while every column takes its part.
          parallel_for((stop - next + 63) / 64, threads, [&](std::size_t t) {
            const std::size_t tile = next + 64 * t;
            for (std::size_t c = 0; c < info.cols; ++c)
              for (std::size_t i = tile; i < std::min(stop, tile + 64); ++i)
                sample.column(c)[i] = block[(rows[i] - first) * info.cols + c];
          });
          next = stop;
        },
        threads, /*check_values=*/false);
  }
  BinnedMatrix binned(info.rows, quantile_edges(sample, binning.max_bins, threads));
  sample = FeatureMatrix();
  for_npy_chunks(
      path, chunk,
      [&](std::size_t first, std::size_t count, const float* block) {
        parallel_ranges(count, threads, [&](std::size_t begin, std::size_t end) {
          binned.set_rows(first + begin, end - begin, [&](std::size_t r, std::size_t c) {
            return block[(begin + r) * info.cols + c];
          });
        });
      },
      threads);
  return binned;
}

Labels read_labels(const std::string& path, std::size_t expected) {
  Labels labels;
  if (path.size() > 4 && path.substr(path.size() - 4) == ".npy") {
    const FeatureMatrix m = read_npy(path);
    if (m.cols != 1) detail::fail(path, ": labels must be a vector, got ", m.rows, "x", m.cols);
    for (std::size_t r = 0; r < m.rows; ++r)
      labels.push_back(to_label(m.column(0)[r], path + ": row " + std::to_string(r)));
  } else {
    const Table t = read_csv(path, "");
    if (t.values.cols != 1) detail::fail(path, ": labels must be one column");
    for (std::size_t r = 0; r < t.values.rows; ++r)
      labels.push_back(to_label(t.values.column(0)[r], path + ": row " + std::to_string(r)));
  }
  if (labels.size() != expected)
    detail::fail(path, ": ", labels.size(), " labels for ", expected,
                 " points (they must be as many)");
  return labels;
}

namespace {

bool is_npy_path(const std::string& path) {
  return path.size() > 4 && path.substr(path.size() - 4) == ".npy";
}

// A 1-D NumPy array of `count` items of type `descr` (little-endian), header padded to 64 bytes.
std::string npy_bytes(const std::string& descr, const void* data, std::size_t count,
                      std::size_t item_size) {
  std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(count) + ",), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes("\x93NUMPY\x01\x00", 8);
  bytes += static_cast<char>(header.size() & 0xFF);
  bytes += static_cast<char>(header.size() >> 8);
  bytes += header;
  bytes.append(static_cast<const char*>(data), count * item_size);
  return bytes;
}

}  // namespace

void write_votes(const std::string& path, const std::vector<std::uint8_t>& votes) {
  if (is_npy_path(path)) {
    write_file_atomically(path, npy_bytes("|u1", votes.data(), votes.size(), 1));
    return;
  }
  std::ostringstream out;
  out << "votes\n";
  for (auto v : votes) out << int(v) << "\n";
  write_file_atomically(path, out.str());
}

void write_probabilities(const std::string& path, const std::vector<float>& probabilities) {
  static_assert(sizeof(float) == 4, "probabilities are written as float32");
  if (is_npy_path(path)) {
    write_file_atomically(path, npy_bytes("<f4", probabilities.data(), probabilities.size(), 4));
    return;
  }
  std::ostringstream out;
  out.precision(9);  // enough digits to read the same float back
  out << "probability\n";
  for (float p : probabilities) out << p << "\n";
  write_file_atomically(path, out.str());
}

}  // namespace handseg::cli
