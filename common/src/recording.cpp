#include "legwheel/recording.hpp"

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "legwheel/logging.hpp"

namespace legwheel {
namespace {

const std::vector<std::string> kMotorSuffix = {"LF_R", "LF_L", "RF_R", "RF_L",
                                               "RH_R", "RH_L", "LH_R", "LH_L"};
const std::vector<std::string> kXyz = {"x", "y", "z"};
const std::vector<std::string> kXz = {"x", "z"};
const std::vector<std::string> kWxyz = {"w", "x", "y", "z"};
const std::vector<std::string> kLegSuffix = {"LF", "RF", "RH", "LH"};
const std::vector<std::string> kWrench = {"fx", "fz", "roll", "pitch"};

// A field visitor: calls f(name, value&) for scalars and f(name, array&, suffixes) for arrays.
// Templated on constness so one description serves the writer, the reader and the header.
template <class S, class F>
void VisitLegTruth(S& l, const std::string& p, F&& f) {
  f(p + "contact", l.contact);
  f(p + "normal_force_n", l.normal_force_n);
  f(p + "f_contact_W", l.f_contact_W, kXyz);
  f(p + "p_contact_W", l.p_contact_W, kXyz);
  f(p + "p_contact_H", l.p_contact_H, kXz);
  f(p + "segment", l.segment);
  f(p + "alpha_rad", l.alpha_rad);
  f(p + "num_points", l.num_points);
}

template <class S, class F>
void VisitLegEstimate(S& l, const std::string& p, F&& f) {
  f(p + "state", l.state);
  f(p + "stance_probability", l.stance_probability);
  f(p + "tau_beta_nm", l.tau_beta_nm);
  f(p + "f_theta_nm", l.f_theta_nm);
  f(p + "f_rm_n", l.f_rm_n);
  f(p + "f_rm_valid", l.f_rm_valid);
  f(p + "segment", l.segment);
  f(p + "alpha_rad", l.alpha_rad);
  f(p + "p_contact_H", l.p_contact_H, kXz);
  f(p + "p_contact_B", l.p_contact_B, kXyz);
  f(p + "f_contact_H", l.f_contact_H, kXz);
}

template <class S, class F>
void Visit(S& s, F&& f, const SensorSample*) {
  f("seq", s.seq);
  f("stamp_s", s.stamp_s);
  f("robot_id", s.robot_id);
  f("motor_angle_rad", s.motor_angle_rad, kMotorSuffix);
  f("motor_torque_nm", s.motor_torque_nm, kMotorSuffix);
  f("gyro_B", s.gyro_B, kXyz);
  f("accel_B", s.accel_B, kXyz);
  f("q_WB", s.q_WB, kWxyz);
}

template <class S, class F>
void Visit(S& s, F&& f, const GroundTruth*) {
  f("seq", s.seq);
  f("stamp_s", s.stamp_s);
  for (int i = 0; i < kNumLegs; ++i) VisitLegTruth(s.legs[i], kLegSuffix[i] + "_", f);
  f("p_WB", s.p_WB, kXyz);
  f("q_WB", s.q_WB, kWxyz);
  f("v_WB_W", s.v_WB_W, kXyz);
  f("w_WB_B", s.w_WB_B, kXyz);
  f("theta_rad", s.theta_rad, kLegSuffix);
  f("beta_rad", s.beta_rad, kLegSuffix);
}

template <class S, class F>
void Visit(S& s, F&& f, const MotorCommand*) {
  f("seq", s.seq);
  f("stamp_s", s.stamp_s);
  f("motor_angle_rad", s.motor_angle_rad, kMotorSuffix);
}

template <class S, class F>
void Visit(S& s, F&& f, const ContactEstimate*) {
  f("seq", s.seq);
  f("stamp_s", s.stamp_s);
  f("robot_id", s.robot_id);
  f("status", s.status);
  for (int i = 0; i < kNumLegs; ++i) VisitLegEstimate(s.legs[i], kLegSuffix[i] + "_", f);
  f("w_body", s.w_body, kWrench);
  f("residual", s.residual);
  f("compute_time_us", s.compute_time_us);
}

template <class T, class F>
void VisitAll(T& row, F&& f) {
  Visit(row, f, static_cast<const std::remove_const_t<T>*>(nullptr));
}

// --- header -------------------------------------------------------------------------------
struct HeaderCollector {
  std::vector<std::string>* out;
  template <class V>
  void operator()(const std::string& name, const V&) const {
    out->push_back(name);
  }
  template <class V, size_t N>
  void operator()(const std::string& name, const std::array<V, N>&,
                  const std::vector<std::string>& sfx) const {
    for (size_t i = 0; i < N; ++i) out->push_back(name + "_" + sfx[i]);
  }
};

// --- writer -------------------------------------------------------------------------------
struct RowWriter {
  std::FILE* f;
  bool* first;
  void Sep() const {
    if (!*first) std::fputc(',', f);
    *first = false;
  }
  void Put(double v) const {
    Sep();
    std::fprintf(f, "%.17g", v);
  }
  void Put(uint64_t v) const {
    Sep();
    std::fprintf(f, "%" PRIu64, v);
  }
  void Put(uint32_t v) const {
    Sep();
    std::fprintf(f, "%" PRIu32, v);
  }
  void Put(int v) const {
    Sep();
    std::fprintf(f, "%d", v);
  }
  void Put(bool v) const {
    Sep();
    std::fputc(v ? '1' : '0', f);
  }
  void Put(RimSegment v) const { Put(static_cast<int>(v)); }
  void Put(ContactState v) const { Put(static_cast<int>(v)); }
  template <class V>
  void operator()(const std::string&, const V& v) const {
    Put(v);
  }
  template <class V, size_t N>
  void operator()(const std::string&, const std::array<V, N>& a,
                  const std::vector<std::string>&) const {
    for (const V& v : a) Put(v);
  }
};

// --- reader -------------------------------------------------------------------------------
struct RowReader {
  const std::vector<std::string>* cells;
  const std::vector<std::string>* names;
  size_t* col;
  const std::string* where;  // "file:line"

  const char* Next() const {
    if (*col >= cells->size()) throw RecordingError(*where + ": too few columns");
    return (*cells)[(*col)++].c_str();
  }
  [[noreturn]] void Bad(const char* text) const {
    throw RecordingError(*where + ": column '" + (*names)[*col - 1] + "': cannot parse '" + text +
                         "'");
  }
  void Get(double& v) const {
    const char* t = Next();
    char* end = nullptr;
    v = std::strtod(t, &end);
    if (end == t || *end != '\0') Bad(t);
  }
  long long GetInt() const {
    const char* t = Next();
    char* end = nullptr;
    errno = 0;
    long long v = std::strtoll(t, &end, 10);
    if (end == t || *end != '\0' || errno) Bad(t);
    return v;
  }
  void Get(uint64_t& v) const {
    const char* t = Next();
    char* end = nullptr;
    errno = 0;
    if (*t == '-') Bad(t);  // strtoull would wrap "-1" to 2^64 - 1
    v = std::strtoull(t, &end, 10);
    if (end == t || *end != '\0' || errno) Bad(t);
  }
  long long GetInt(long long lo, long long hi) const {
    const long long v = GetInt();
    if (v < lo || v > hi) {
      throw RecordingError(*where + ": column '" + (*names)[*col - 1] + "': " + std::to_string(v) +
                           " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return v;
  }
  void Get(uint32_t& v) const { v = static_cast<uint32_t>(GetInt(0, UINT32_MAX)); }
  void Get(int& v) const { v = static_cast<int>(GetInt(INT32_MIN, INT32_MAX)); }
  void Get(bool& v) const { v = GetInt(0, 1) != 0; }
  void Get(RimSegment& v) const {
    v = static_cast<RimSegment>(GetInt(static_cast<int>(RimSegment::kNone), kNumSegments - 1));
  }
  void Get(ContactState& v) const {
    v = static_cast<ContactState>(
        GetInt(static_cast<int>(ContactState::kInvalid), static_cast<int>(ContactState::kStance)));
  }
  template <class V>
  void operator()(const std::string&, V& v) const {
    Get(v);
  }
  template <class V, size_t N>
  void operator()(const std::string&, std::array<V, N>& a, const std::vector<std::string>&) const {
    for (V& v : a) Get(v);
  }
};

// Throws naming the first non-finite double of a row (ground truth has no missing values).
struct FiniteCheck {
  const std::string* where;
  void Check(const std::string& name, double v) const {
    if (!std::isfinite(v)) {
      throw RecordingError(*where + ": column '" + name + "': " + std::to_string(v) +
                           " is not a finite number");
    }
  }
  template <class V>
  void operator()(const std::string& name, const V& v) const {
    if constexpr (std::is_same_v<V, double>) Check(name, v);
  }
  template <class V, size_t N>
  void operator()(const std::string& name, const std::array<V, N>& a,
                  const std::vector<std::string>& sfx) const {
    if constexpr (std::is_same_v<V, double>) {
      for (size_t i = 0; i < N; ++i) Check(name + "_" + sfx[i], a[i]);
    }
  }
};

template <class T>
void CheckValues(const T&, const std::string&) {}
void CheckValues(const GroundTruth& row, const std::string& where) {
  VisitAll(row, FiniteCheck{&where});
}

// seq and stamp_s rise strictly from row to row.
template <class T>
void CheckOrder(const T& row, const T& prev, size_t prev_line, const std::string& where) {
  const std::string prev_row = " (line " + std::to_string(prev_line) + ": ";
  if (row.seq == prev.seq) {
    throw RecordingError(where + ": duplicated seq " + std::to_string(row.seq) + prev_row +
                         "the same seq)");
  }
  if (row.seq < prev.seq) {
    throw RecordingError(where + ": seq " + std::to_string(row.seq) + " goes backwards" + prev_row +
                         "seq " + std::to_string(prev.seq) + "); rows must be in recording order");
  }
  if (!(row.stamp_s > prev.stamp_s)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ": stamp_s %.17g is not after the previous row's %.17g",
                  row.stamp_s, prev.stamp_s);
    throw RecordingError(where + buf + prev_row + "seq " + std::to_string(prev.seq) + ")");
  }
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

template <class T>
std::vector<std::string> CsvColumns() {
  std::vector<std::string> names;
  T dummy{};
  VisitAll(dummy, HeaderCollector{&names});
  return names;
}

template <class T>
CsvWriter<T>::CsvWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw RecordingError(path + ": cannot open for writing: " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
  const auto names = CsvColumns<T>();
  for (size_t i = 0; i < names.size(); ++i) {
    std::fputs(names[i].c_str(), file_);
    std::fputc(i + 1 < names.size() ? ',' : '\n', file_);
  }
}

template <class T>
CsvWriter<T>::~CsvWriter() {
  if (file_) std::fclose(file_);
}

template <class T>
void CsvWriter<T>::Write(const T& row) {
  bool first = true;
  VisitAll(row, RowWriter{file_, &first});
  std::fputc('\n', file_);
}

template <class T>
void CsvWriter<T>::Flush() {
  if (std::fflush(file_) != 0 || std::ferror(file_)) {
    const int err = errno;
    throw RecordingError(path_ + ": write failed: " + (err ? std::strerror(err) : "I/O error"));
  }
}

template <class T>
std::vector<T> ReadCsv(const std::string& path, std::vector<std::string>* warnings) {
  std::ifstream in(path);
  if (!in) throw RecordingError(path + ": cannot open recording");
  const auto names = CsvColumns<T>();
  std::string line;
  if (!std::getline(in, line)) throw RecordingError(path + ": empty file (no header)");
  const auto header = SplitCsv(line);
  if (header != names) {
    size_t i = 0;
    while (i < header.size() && i < names.size() && header[i] == names[i]) ++i;
    throw RecordingError(path + ": header does not match the expected columns at column " +
                         std::to_string(i + 1) + " (expected '" +
                         (i < names.size() ? names[i] : std::string("<end>")) + "')");
  }
  std::vector<T> rows;
  size_t line_no = 1, prev_line = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no);
    if (in.eof()) {  // no end of line: the writer stopped inside this row
      if (line.empty()) break;
      const std::string text = where + ": last row is cut off (no end of line; " +
                               std::to_string(SplitCsv(line).size()) + " of " +
                               std::to_string(names.size()) + " columns), skipped; using the " +
                               std::to_string(rows.size()) + " complete rows before it";
      if (warnings) {
        warnings->push_back(text);
      } else {
        GetLogger("recording")->warn("{}", text);
      }
      break;
    }
    if (line.empty()) continue;
    const auto cells = SplitCsv(line);
    if (cells.size() != names.size()) {
      throw RecordingError(where + ": " + std::to_string(cells.size()) + " columns, expected " +
                           std::to_string(names.size()));
    }
    T row{};
    size_t col = 0;
    VisitAll(row, RowReader{&cells, &names, &col, &where});
    CheckValues(row, where);
    if (!rows.empty()) CheckOrder(row, rows.back(), prev_line, where);
    rows.push_back(row);
    prev_line = line_no;
  }
  return rows;
}

#define LEGWHEEL_INSTANTIATE(T)                      \
  template std::vector<std::string> CsvColumns<T>(); \
  template class CsvWriter<T>;                       \
  template std::vector<T> ReadCsv<T>(const std::string&, std::vector<std::string>*);
LEGWHEEL_INSTANTIATE(SensorSample)
LEGWHEEL_INSTANTIATE(GroundTruth)
LEGWHEEL_INSTANTIATE(MotorCommand)
LEGWHEEL_INSTANTIATE(ContactEstimate)
#undef LEGWHEEL_INSTANTIATE

}  // namespace legwheel
