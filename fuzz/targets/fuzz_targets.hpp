// The fuzz targets: each takes arbitrary bytes, feeds them to one input path of the project and
// returns 0. Expected rejections (ConfigError, RecordingError, a sample failing validation) are
// normal returns; a crash, a sanitizer report or a hang is a finding. The same functions run
// under libFuzzer (fuzz/libfuzzer_main.cpp, LEGWHEEL_FUZZ=ON) and in the normal build over the
// seed corpora and the saved crash inputs (fuzz/regression_test.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace legwheel::fuzz {

int FuzzRobotConfig(const uint8_t* data, size_t size);      ///< LoadRobotDescriptionFromString
int FuzzSimConfig(const uint8_t* data, size_t size);        ///< sim::LoadSimConfigFromString
int FuzzEstimatorConfig(const uint8_t* data, size_t size);  ///< LoadEstimatorConfigFromString
int FuzzGaitConfig(const uint8_t* data, size_t size);       ///< gaits::LoadGaitFromString
int FuzzRecording(const uint8_t* data, size_t size);        ///< ReadCsv of the four row types
/// CDR bytes of rt/<ns>/sensor_sample (4-byte encapsulation header + XCDR1 payload) ->
/// Cyclone's normalisation and deserialisation -> the transport's conversion -> validation ->
/// one estimator step. Needs LEGWHEEL_WITH_DDS.
int FuzzDdsSample(const uint8_t* data, size_t size);

}  // namespace legwheel::fuzz
