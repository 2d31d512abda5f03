// The HDF5 side of the recorder (recorder_hdf5.cpp), for recorder.cpp only: one file, a
// dataset per topic, appended in blocks of rows.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "heliflex/recorder.hpp"

namespace heliflex {

Hdf5RecordingPtr hdf5_open(const std::string& path);
// A dataset `name` of doubles with one column per name in `columns` (a CSV header); returns its
// index for hdf5_append_row.
int hdf5_create_dataset(Hdf5Recording& h, const std::string& name, const std::string& columns,
                        const std::vector<std::size_t>& integer_columns);
void hdf5_append_row(Hdf5Recording& h, int dataset, const std::vector<double>& values);
void hdf5_flush(Hdf5Recording& h);  // writes the buffered rows and flushes the file

}  // namespace heliflex
