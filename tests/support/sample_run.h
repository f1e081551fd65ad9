#pragma once

#include "frontend/io/recorded_run.h"

#include <string>

namespace stripeslam::testing {

// A small, valid recorded run in memory: the ERS-7 chain and camera, the
// nominal laser plane, `num_frames` frames at 15 Hz with joints, ground and
// commands at 30 Hz.
RecordedRun MakeSampleRun(int num_frames = 5);

// Writes MakeSampleRun() into `folder` with tiny PNG images, and returns the
// folder. Used by tests that corrupt one file and expect a clear error.
std::string WriteSampleRun(const std::string& folder, int num_frames = 5);

// A fresh, empty temporary folder for one test (removed first if present),
// named per process so tests running in parallel never share one.
std::string TemporaryFolder(const std::string& name);

}  // namespace stripeslam::testing
