// The along-fault profile figure of `smear predict --plot FILE` (issue 6).
//
// Four panels sharing a depth axis (depth positive down, metres):
//  1. the footwall and hanging-wall columns against the fault (coloured by lithology,
//     labelled with the layer names; the hanging wall offset by the throw) with a strip on
//     the fault coloured by the juxtaposition at each station;
//  2. SGR [%] along the fault (Yielding et al. 1997), the 20 % guide line, and with
//     --samples the P10–P90 band and the P50;
//  3. CSP (Eq. 1, summed over the cutoffs) along the fault;
//  4. the modelled smear thickness [m] (Eq. 5 mean with the CSP-like profile), with one bar
//     per clay bed over its smear interval (top of the footwall cutoff to base of the
//     hanging-wall cutoff): green where the smear is continuous (SSF <= SSFc), red where SSF
//     exceeds SSFc, labelled with the bed's SSF, mean thickness and, with --samples, its
//     P10–P90 and probability of continuity.
// Format by extension (.png/.svg/.pdf, canvas.hpp); written atomically.
#pragma once

#include <string>

#include "smear/analytic/prediction.hpp"
#include "smear/analytic/uncertainty.hpp"

namespace smear::cli::figures {

/// Canvas size of the profile figure [pt]; a PNG has twice as many pixels each way.
inline constexpr double kProfileWidthPt = 1000;
inline constexpr double kProfileHeightPt = 640;

void draw_profile_plot(const std::string& path, const analytic::Stratigraphy& strat,
                       const analytic::Fault& fault, const analytic::Prediction& prediction,
                       const analytic::PredictionDistribution* distribution = nullptr);

}  // namespace smear::cli::figures
