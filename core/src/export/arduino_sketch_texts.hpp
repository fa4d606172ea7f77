// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The sketch's fixed texts (arduino_sketch_texts.cpp), which arduino.cpp writes next to the generated
// recolab_robot.h.

namespace recolab::exporter::detail {

/// recolab_net.h: the network step in plain C (C99), over the tables of recolab_robot.h.
extern const char* const kNetHeader;
/// The firmware, @NAME@.ino; @NAME@ is replaced by the robot name.
extern const char* const kSketch;
/// The Makefile for Debian's arduino-mk; @NAME@ is replaced by the robot name.
extern const char* const kMakefile;

}  // namespace recolab::exporter::detail
