// Lithology and juxtaposition classes of the analytic fault-seal model.
#pragma once

namespace smear::analytic {

/// Lithology of a bed: clay beds are smear sources; every other bed counts as sand.
enum class Lithology { sand, clay };
const char* to_string(Lithology l);  ///< "sand", "clay"

/// What lies against what at a point of the fault.
enum class Juxtaposition { sand_sand, sand_clay, clay_clay };
const char* to_string(Juxtaposition j);  ///< "sand-sand", "sand-clay", "clay-clay"

/// Juxtaposition class of the footwall and hanging-wall beds meeting at a fault point
/// (the Allan-diagram classification, Allan 1989; Knipe 1997).
/// Inputs: footwall, hanging_wall lithologies. Output: sand-sand, sand-clay (either
/// order) or clay-clay.
Juxtaposition juxtaposition_of(Lithology footwall, Lithology hanging_wall);

}  // namespace smear::analytic
