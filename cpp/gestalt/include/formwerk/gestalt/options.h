// The Gestalt module's options as the faces see them (CLI flags, JS keys, the web form), declared
// once: names, defaults (from the option structs), ranges, units and help.
#pragma once

#include "formwerk/core/options.h"
#include "formwerk/gestalt/abstraction.h"
#include "formwerk/gestalt/grouping.h"
#include "formwerk/gestalt/scenes.h"
#include "formwerk/gestalt/sketch.h"

namespace formwerk::gestalt {

// "gestalt": the grouping (neighbours, restarts, similarity, visibility, views, direction; in
// JS also view, a camera object, and triangleGroups).
const OptionSchema& grouping_schema();
// The grouping options; `view` (a camera object's JSON) is read when given.
GroupingOptions grouping_options(const OptionValues& values, OptionFace face = OptionFace::api);

// A camera object {eye, target, up, fov} or {view, projection}, with an optional "aspect" (width
// over height of the view it was drawn in): the `view` option's value, or a CLI --view file.
Camera view_camera(const std::string& json);

// "gestaltSketch": sketch-driven abstraction (gallery, intentWeight, embrace, minFeature, relief).
const OptionSchema& sketch_schema();
SketchOptions sketch_options(const OptionValues& values);

// "gestaltAuto": automatic abstraction (targetElements, keep, embrace, minFeature, relief; in JS
// also degree and lasso, which the session resolves).
const OptionSchema& auto_abstraction_schema();
AutoAbstractionOptions auto_abstraction_options(const OptionValues& values);

// "gestaltOperator": one group abstracted by an operator (group, operator, count, alpha,
// minFeature, relief, transfer): `formwerk abstract --group`.
const OptionSchema& operator_schema();

// "gestaltScene": the built-in scenes' perturbation (jitter, drop, seed).
const OptionSchema& scene_schema();
SceneOptions scene_options(const OptionValues& values);

}  // namespace formwerk::gestalt
