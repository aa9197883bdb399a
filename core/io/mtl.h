#pragma once
// Wavefront MTL material libraries, read and written for Phong materials (docs/models.md).
// Keys used: newmtl, Ka, Kd, Ks, Ns, map_Kd and map_Ks (CONTRACT §6's kdMap and ksMap; the
// spec's options before the file name, -o -s -t -mm -bm -clamp …, are accepted and dropped).
// Keys ignored (accepted, not kept): d, Tr, illum, Ke, Ni, Tf, the other map_*, bump, disp,
// decal, refl, PBR extensions (Pr, Pm, ...) and any unknown keyword.
// Ns is the Phong exponent: MTL's Ns (0–1000 in Blender and most tools) maps 1:1 to
// Material::shininess, both ways; values above 1000 are read and written unchanged.
#include "core/io/error.h"
#include "core/model/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace core {

/// Largest MTL file readMtl accepts (bytes).
inline constexpr std::uint64_t kMaxMtlFileBytes = 16ull * 1024ull * 1024ull;

/// Parses MTL text. `label` names the source in errors. Each `newmtl NAME` (NAME = the rest of
/// the line, trimmed; may contain spaces) starts a material with Material's defaults; `Ka`,
/// `Kd`, `Ks` take 3 numbers (or 1, meaning grey, as the MTL spec allows) and `Ns` takes 1;
/// all must be finite and ≥ 0. `#` at the start of a word begins a comment; keywords are
/// case-insensitive; CRLF line ends are accepted. Errors: Error{label, "line N", reason},
/// e.g. "line 7" / "Kd needs 3 numbers (r g b) or 1 (grey), got 2", "Ka before any newmtl",
/// "Ns: 'nan' is not a finite number", "Ks must not be negative". Text with no newmtl gives an
/// empty list.
Result<std::vector<Material>> parseMtl(const std::string &text, const std::string &label = "");
/// Reads and parses an MTL file (missing, directory, larger than kMaxMtlFileBytes, or holding
/// NUL bytes: an Error). Relative map paths are resolved against the file's folder.
Result<std::vector<Material>> readMtl(const std::string &path);
/// The materials as MTL: a comment header, then per material `newmtl`, `Ka`, `Kd`, `Ks`, `Ns`,
/// and `map_Kd`, `map_Ks` where the material has them (their paths as they are).
/// Numbers are printed in the shortest form that reads back to the same double, so
/// parseMtl(writeMtl(m)) == m exactly for names without line breaks or surrounding spaces
/// (a line break in a name is written as a space, surrounding spaces are trimmed and an empty
/// name is written as "unnamed").
std::string writeMtl(const std::vector<Material> &materials);
/// Writes writeMtl(materials) atomically (core::writeFileAtomically): the old file stays
/// intact on any failure.
Result<void> saveMtl(const std::vector<Material> &materials, const std::string &path);

}  // namespace core
