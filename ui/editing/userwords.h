#pragma once
// What the editor tells the user, in the user's words: a scene-file path such as
// "lights[0].intensity" or "objects[1].material.shininess" becomes `light "Key": intensity I`
// or `object "ball": shininess α`, and a shader-variant key becomes a plain description of
// what the viewport's shader handles ("1 point light, attenuation, Phong per pixel").
// Status bar, tooltips and rejection messages go through here; files and the command line
// keep the contract's paths (CONTRACT §3).
#include "core/model/scene.h"

#include <QString>

namespace ui {

/// `path` (a JSON path into `scene`, as core::validateScene and core::stabilityWarnings give
/// it) as the user sees that value in the panels. Unknown paths come back unchanged.
QString describeScenePath(const std::string &path, const core::Scene &scene);
/// The panels' words for a scene-file key (a path's last component: "cutoffDeg" → "cone cutoff
/// angle", "ka" → "ambient k_a"); empty for a key the table lacks.
QString fieldWords(const QString &key);
/// "WHAT: REASON" with WHAT = describeScenePath(path) (just REASON when path is empty).
QString describeProblem(const std::string &path, const std::string &reason, const core::Scene &scene);
/// The label the panels use for a light: its name, else its type and 1-based number among
/// the lights ("Point light 2").
QString lightLabel(const core::Scene &scene, int index);
/// The label of an object: its name, else "Object N".
QString objectLabel(const core::Scene &scene, int index);

}  // namespace ui
