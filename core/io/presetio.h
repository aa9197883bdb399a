#pragma once
// Preset files: one material ("format": "phong-material") or a light rig ("format":
// "phong-lights"), version 1, JSON. They are read by the same code as scene files, so a material
// or a light is accepted, defaulted and rejected exactly as inside a scene (CONTRACT §2), and
// written atomically like scenes. Paths are the caller's choice (the editor uses
// QStandardPaths); nothing here knows where presets live.
//
//   { "format": "phong-material", "version": 1,
//     "material": { "name": "gold", "ka": […], "kd": […], "ks": […], "shininess": 51.2 } }
//   { "format": "phong-lights", "version": 1, "lights": [ { "type": "ambient", … }, … ] }
#include "core/io/error.h"
#include "core/model/scene.h"

#include <cstddef>
#include <string>
#include <vector>

namespace core {

/// Largest preset file accepted (bytes).
inline constexpr size_t kMaxPresetFileBytes = 4u * 1024u * 1024u;

/// Parses a material preset; errors as parseScene's ("material.ks: must not be negative").
Result<Material> parseMaterialPreset(const std::string &text, const std::string &fileLabel = "");
/// The preset as JSON (2-space indent, trailing newline); parse(write(m)) == m.
std::string writeMaterialPreset(const Material &material);
/// Reads a material preset file (missing, directory, empty, too large, binary: an Error).
Result<Material> readMaterialPresetFile(const std::string &path);
/// Validates, then writes atomically (the old file stays intact on any failure).
Result<void> saveMaterialPresetFile(const Material &material, const std::string &path);

/// Parses a light-rig preset; errors name "lights[i].field" as in a scene.
Result<std::vector<Light>> parseLightRigPreset(const std::string &text, const std::string &fileLabel = "");
/// The rig as JSON; parse(write(lights)) == lights.
std::string writeLightRigPreset(const std::vector<Light> &lights);
Result<std::vector<Light>> readLightRigPresetFile(const std::string &path);
/// Validates, then writes atomically.
Result<void> saveLightRigPresetFile(const std::vector<Light> &lights, const std::string &path);

}  // namespace core
