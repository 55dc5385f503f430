#include "smear/analytic/lithology.hpp"

namespace smear::analytic {

const char* to_string(Lithology l) { return l == Lithology::clay ? "clay" : "sand"; }

const char* to_string(Juxtaposition j) {
  switch (j) {
    case Juxtaposition::sand_sand:
      return "sand-sand";
    case Juxtaposition::sand_clay:
      return "sand-clay";
    case Juxtaposition::clay_clay:
      return "clay-clay";
  }
  return "sand-sand";
}

Juxtaposition juxtaposition_of(Lithology footwall, Lithology hanging_wall) {
  const int clays = (footwall == Lithology::clay) + (hanging_wall == Lithology::clay);
  return clays == 0 ? Juxtaposition::sand_sand
                    : (clays == 1 ? Juxtaposition::sand_clay : Juxtaposition::clay_clay);
}

}  // namespace smear::analytic
