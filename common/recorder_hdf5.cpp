// HDF5 recording (libhdf5, Debian libhdf5-dev): RUN/recording.h5 holds one dataset per topic,
// /controls, /airframe_state, /rotor_loads, /rotor_state, /blade_loads: doubles, one row per
// recorded sample, one column per CSV column, chunked (256 rows) and compressed (shuffle, deflate
// 4), grown as the run goes. Attributes of each dataset: "columns" (the CSV header, units in
// brackets), "units" (the units alone, comma-separated, empty where a column has none) and
// "integer_columns" (the 0-based columns that are integers: step, blade). The file carries
// "format" = "heliflex recording 1". Rows are buffered and written every 256 rows and at each
// flush (the recorder flushes every 200 ms and at the end). The file is in HDF5's latest format
// and switches to SWMR (single writer, multiple readers) at the first flush after every topic's
// dataset exists: from then on a reader that opens it with SWMR read access (h5py:
// File(path, "r", libver="latest", swmr=True); hdf5_to_csv below) reads it while the run goes on,
// up to the last flush, and after a crash of the recorder the same way.
#include "recorder_hdf5.hpp"

#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "heliflex/errors.hpp"

namespace heliflex {

namespace {
constexpr const char* kFormat = "heliflex recording 1";
constexpr hsize_t kBlockRows = 256;

struct Dataset {
  std::string name;
  hid_t id = H5I_INVALID_HID;
  hsize_t columns = 0, rows = 0;  // rows already in the file
  std::vector<double> buffer;     // rows not yet written, row-major
};

void check(herr_t rc, const std::string& what, const std::string& path) {
  if (rc < 0) throw std::runtime_error("HDF5: " + what + " failed for " + path);
}

void write_string_attribute(hid_t obj, const char* name, const std::string& value,
                            const std::string& path) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t rc = attr < 0 ? -1 : H5Awrite(attr, type, value.data());
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  check(rc, std::string("writing attribute ") + name, path);
}

// A string attribute, or nullopt when it is missing or not a string.
std::optional<std::string> read_string_attribute(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return std::nullopt;
  const hid_t attr = H5Aopen(obj, name, H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  std::optional<std::string> out;
  if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) == 0) {
    std::string s(H5Tget_size(type), '\0');
    if (H5Aread(attr, type, s.data()) >= 0) {
      s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
      out = s;
    }
  }
  H5Tclose(type);
  H5Aclose(attr);
  return out;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (true) {
    const std::size_t b = s.find(',', a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) return out;
    a = b + 1;
  }
}

std::string units_of(const std::string& columns) {
  std::string u;
  bool first = true;
  for (const std::string& c : split(columns)) {
    if (!first) u += ',';
    first = false;
    const auto a = c.find('['), b = c.rfind(']');
    if (a != std::string::npos && b != std::string::npos && b > a) u += c.substr(a + 1, b - a - 1);
  }
  return u;
}
}  // namespace

class Hdf5Recording {
 public:
  explicit Hdf5Recording(const std::string& p) : path(p) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions naming the file
    // The latest file format: SWMR needs it (readable with HDF5 1.10 and later).
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (file < 0) throw std::runtime_error("cannot create " + path + " (HDF5)");
    write_string_attribute(file, "format", kFormat, path);
  }
  ~Hdf5Recording() {
    try {
      write_all();
    } catch (const std::exception&) {
      // the destructor must not throw; what was flushed before is in the file
    }
    for (Dataset& d : sets)
      if (d.id >= 0) H5Dclose(d.id);
    if (file >= 0) H5Fclose(file);
  }
  void write(Dataset& d) {
    const hsize_t n = d.buffer.size() / d.columns;
    if (n == 0) return;
    const hsize_t dims[2] = {d.rows + n, d.columns};
    check(H5Dset_extent(d.id, dims), "extending /" + d.name, path);
    const hid_t fs = H5Dget_space(d.id);
    const hsize_t start[2] = {d.rows, 0}, count[2] = {n, d.columns};
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
    const hid_t ms = H5Screate_simple(2, count, nullptr);
    const herr_t rc = H5Dwrite(d.id, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, d.buffer.data());
    H5Sclose(ms);
    H5Sclose(fs);
    check(rc, "writing /" + d.name, path);
    d.rows += n;
    d.buffer.clear();
  }
  void write_all() {
    for (Dataset& d : sets) write(d);
  }
  std::string path;
  hid_t file = H5I_INVALID_HID;
  std::vector<Dataset> sets;
  bool swmr = false;  // SWMR writing started (no new dataset or attribute after it)
};

Hdf5RecordingPtr hdf5_open(const std::string& path) {
  return Hdf5RecordingPtr(new Hdf5Recording(path));
}

void Hdf5RecordingDeleter::operator()(Hdf5Recording* h) const {
  delete h;
}

int hdf5_create_dataset(Hdf5Recording& h, const std::string& name, const std::string& columns,
                        const std::vector<std::size_t>& integer_columns) {
  Dataset d;
  d.name = name;
  d.columns = split(columns).size();
  const hsize_t dims[2] = {0, d.columns}, maxdims[2] = {H5S_UNLIMITED, d.columns};
  const hid_t space = H5Screate_simple(2, dims, maxdims);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  const hsize_t chunk[2] = {kBlockRows, d.columns};
  H5Pset_chunk(dcpl, 2, chunk);
  H5Pset_shuffle(dcpl);
  H5Pset_deflate(dcpl, 4);
  d.id = H5Dcreate2(h.file, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  H5Sclose(space);
  if (d.id < 0) throw std::runtime_error("HDF5: creating /" + name + " failed for " + h.path);
  write_string_attribute(d.id, "columns", columns, h.path);
  write_string_attribute(d.id, "units", units_of(columns), h.path);
  std::vector<int> ints(integer_columns.begin(), integer_columns.end());
  const hsize_t n = ints.size();
  const hid_t aspace = H5Screate_simple(1, &n, nullptr);
  const hid_t attr =
      H5Acreate2(d.id, "integer_columns", H5T_STD_I32LE, aspace, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t rc = attr < 0 ? -1 : H5Awrite(attr, H5T_NATIVE_INT, ints.data());
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(aspace);
  check(rc, "writing /" + name + " integer_columns", h.path);
  d.buffer.reserve(kBlockRows * d.columns);
  h.sets.push_back(std::move(d));
  return static_cast<int>(h.sets.size()) - 1;
}

void hdf5_append_row(Hdf5Recording& h, int dataset, const std::vector<double>& values) {
  Dataset& d = h.sets[static_cast<std::size_t>(dataset)];
  if (values.size() != d.columns)
    throw std::logic_error("HDF5 recording: a row of " + std::to_string(values.size()) +
                           " values for /" + d.name + " of " + std::to_string(d.columns));
  d.buffer.insert(d.buffer.end(), values.begin(), values.end());
  if (d.buffer.size() >= kBlockRows * d.columns) h.write(d);
}

void hdf5_flush(Hdf5Recording& h) {
  h.write_all();
  check(H5Fflush(h.file, H5F_SCOPE_GLOBAL), "flushing", h.path);
  if (!h.swmr && h.sets.size() == std::size(kRecordedTopicNames)) {
    check(H5Fstart_swmr_write(h.file), "starting SWMR writing", h.path);
    h.swmr = true;
  }
}

void hdf5_to_csv(const std::string& file, const std::string& out_dir) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!std::filesystem::exists(file)) throw ConfigError(file, "(file)", "does not exist");
  if (H5Fis_hdf5(file.c_str()) <= 0) throw ConfigError(file, "(file)", "is not an HDF5 file");
  // SWMR read access: a recording still being written, or whose recorder crashed, reads up to
  // its last flush. A file that never switched to SWMR opens without it.
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  if (f < 0) f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    throw ConfigError(file, "(file)",
                      "cannot be opened: a recorder is still writing it and has not switched to "
                      "SWMR yet (it does once every topic has recorded a row)");
  struct Closer {
    hid_t f;
    ~Closer() { H5Fclose(f); }
  } closer{f};
  if (read_string_attribute(f, "format") != std::string(kFormat))
    throw ConfigError(file, "format",
                      std::string("not a heliflex recording (needs '") + kFormat + "')");
  std::filesystem::create_directories(out_dir);
  std::vector<double> all, row;
  std::string line;
  for (const char* name : kRecordedTopicNames) {
    CsvFile csv((std::filesystem::path(out_dir) / (std::string(name) + ".csv")).string());
    if (H5Lexists(f, name, H5P_DEFAULT) <= 0) continue;  // never recorded: empty, as the CSV's
    const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    if (d < 0) throw ConfigError(file, name, "cannot be opened");
    const auto columns = read_string_attribute(d, "columns");
    std::vector<std::size_t> ints;
    if (H5Aexists(d, "integer_columns") > 0) {
      const hid_t a = H5Aopen(d, "integer_columns", H5P_DEFAULT);
      const hid_t s = H5Aget_space(a);
      std::vector<int> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
      if (!v.empty()) H5Aread(a, H5T_NATIVE_INT, v.data());
      H5Sclose(s);
      H5Aclose(a);
      ints.assign(v.begin(), v.end());
    }
    const hid_t space = H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    const bool two_d = H5Sget_simple_extent_ndims(space) == 2;
    if (two_d) H5Sget_simple_extent_dims(space, dims, nullptr);
    if (!columns || !two_d || dims[1] != split(*columns).size()) {
      H5Sclose(space);
      H5Dclose(d);
      throw ConfigError(file, name, "not a recorded topic (a 2-D dataset with its columns)");
    }
    csv.header(*columns);
    // In blocks of rows, so that a long recording does not have to fit in memory at once.
    const hsize_t block = 4096;
    for (hsize_t r0 = 0; r0 < dims[0]; r0 += block) {
      const hsize_t n = std::min(block, dims[0] - r0);
      const hsize_t start[2] = {r0, 0}, count[2] = {n, dims[1]};
      H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
      const hid_t ms = H5Screate_simple(2, count, nullptr);
      all.resize(n * dims[1]);
      const herr_t rc = H5Dread(d, H5T_NATIVE_DOUBLE, ms, space, H5P_DEFAULT, all.data());
      H5Sclose(ms);
      if (rc < 0) {
        H5Sclose(space);
        H5Dclose(d);
        throw ConfigError(file, name, "cannot be read");
      }
      for (hsize_t i = 0; i < n; ++i) {
        row.assign(all.begin() + static_cast<std::ptrdiff_t>(i * dims[1]),
                   all.begin() + static_cast<std::ptrdiff_t>((i + 1) * dims[1]));
        format_csv_row(row, ints, line);
        csv.row(line);
      }
    }
    H5Sclose(space);
    H5Dclose(d);
  }
}

}  // namespace heliflex
