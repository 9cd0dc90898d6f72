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
/// Rows reach the file when the stdio buffer fills or at Flush(); a process killed between two
/// flushes leaves the file ending in a cut row, which ReadCsv skips with a warning.
template <class T>
class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  void Write(const T& row);
  /// Writes the buffered rows to the file. Does not allocate. Throws RecordingError naming the
  /// file when a write failed (now or since the last Flush, e.g. a full disk).
  void Flush();
  const std::string& path() const { return path_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
};

/// Reads a whole CSV recording of T. Throws RecordingError naming the file, line and column
/// when the header does not match CsvColumns<T>(), a value does not parse or is out of its
/// range (unsigned values with a sign, flags other than 0 / 1, segments and states outside
/// their enums, any non-finite ground-truth value), or the rows are not in order: seq and
/// stamp_s must rise strictly from row to row (a duplicated, shuffled or reversed recording is
/// refused, naming the row). A last row without its end of line (the writer was killed or the
/// disk was full) is skipped: the rows before it are returned and one warning naming the file
/// and line goes to *warnings, or to the "recording" logger when warnings is null.
template <class T>
std::vector<T> ReadCsv(const std::string& path, std::vector<std::string>* warnings = nullptr);

/// Standard file names inside a recording folder.
constexpr const char* kSensorsCsv = "sensors.csv";
constexpr const char* kTruthCsv = "truth.csv";
constexpr const char* kCommandsCsv = "commands.csv";
constexpr const char* kEstimatesCsv = "estimates.csv";

}  // namespace legwheel
