#pragma once
// sequence.yaml: load and validate into sequence::SequenceDescription, and save. Layout in
// docs/sequence-format.md. A camera entry either holds its model inline or references a camera
// file (`file:`, relative to the sequence.yaml's folder), optionally overriding its mount.
//
// Errors name the file, line, key and what was expected; unknown keys are errors; the first
// error is returned. Paths in the result are as written (relative to the sequence directory).
// Thread-safe.

#include <filesystem>
#include <string>

#include "core/result.h"
#include "core/status.h"
#include "sequence/sequence.h"

namespace aotrack::sequence {

core::Result<sequence::SequenceDescription> load_sequence_yaml(const std::filesystem::path& file);
// `name` stands for the file in messages; camera `file:` references resolve against base_dir.
core::Result<sequence::SequenceDescription> parse_sequence_yaml(
    const std::string& text, const std::string& name, const std::filesystem::path& base_dir);

// Writes a self-contained sequence.yaml (cameras inline, angles in degrees, start_utc ISO-8601).
// Validates the description first (same rules as loading) and fails without writing if invalid.
core::Status save_sequence_yaml(const sequence::SequenceDescription& desc,
                                const std::filesystem::path& file);
std::string sequence_yaml_string(const sequence::SequenceDescription& desc);

// The constraints load_sequence_yaml enforces, on a description built in code: every violation,
// one per line; empty when valid.
std::string validate_sequence_description(const sequence::SequenceDescription& desc);

}  // namespace aotrack::sequence
