// CSV recordings of the plain types in types.hpp: one header row, one row per sample, columns
// named "<field>" or "<field>_<suffix>" (suffixes: leg names, motor names LF_R..LH_L, x/y/z,
// w/x/y/z). Numbers are written with 17 significant digits, so a replay from a recording
// reproduces the in-memory run bit for bit. Load one in Python with pandas.read_csv(path).
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "legwheel/types.hpp"

namespace legwheel {

class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Column names of the CSV recording of T (SensorSample, GroundTruth, MotorCommand,
/// ContactEstimate), in file order.
template <class T>
std::vector<std::string> CsvColumns();

/// Appends rows of T to a CSV file; writes the header on construction.
/// Write() does not allocate (buffered stdio). Throws RecordingError if the file cannot be made.
template <class T>
class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  void Write(const T& row);
  void Flush();

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
};

/// Reads a whole CSV recording of T. Throws RecordingError naming the file, line and column
/// when the header does not match CsvColumns<T>() or a value does not parse.
template <class T>
std::vector<T> ReadCsv(const std::string& path);

/// Standard file names inside a recording folder.
constexpr const char* kSensorsCsv = "sensors.csv";
constexpr const char* kTruthCsv = "truth.csv";
constexpr const char* kCommandsCsv = "commands.csv";
constexpr const char* kEstimatesCsv = "estimates.csv";

}  // namespace legwheel
