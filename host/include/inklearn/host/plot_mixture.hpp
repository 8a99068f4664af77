#pragma once
/// \file plot_mixture.hpp
/// Figures of a mixture fit, shared by `inklearn fit --figures` and the character pipeline
/// (docs/curved-mixtures.md, "Figures"): the components of a 2-D mixture over its samples (the
/// paper's Fig. 2) and the EM log-likelihood trace per iteration (its Fig. 3).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "inklearn/core/kinds/mixture_model.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/host/plot.hpp"

namespace inklearn::host::plot {

/// Points along a 2-D component's axis and the unit normals there.
struct AxisBand {
  Eigen::MatrixXd axis;    ///< n x 2
  Eigen::MatrixXd normal;  ///< n x 2, unit, towards +y2 of the component frame y = Q (x - T)
  /// The closed outline of the band `half_width` either side of the axis: one side forwards, the
  /// other backwards, and the first point again (2n + 1 rows).
  Eigen::MatrixXd outline(double half_width) const;
};

/// The axis of a 2-D component between the arc positions `l1_lo` and `l1_hi` (L1 of
/// AxisCoordinates), at `points` >= 2 evenly spaced arc positions: CURVED, the parabola
/// y2 = c y1^2 + b of its frame; LINEAR, its major principal line through the mean.
AxisBand component_axis(const Component& c, double l1_lo, double l1_hi, int points = 40);

/// Draws a fitted 2-D mixture: the samples coloured by their argmax component k
/// (palette(first_colour + k)) and, for every component with samples, its axis over their L1
/// range (curved solid, straight dashed), a translucent band of 3 sigma across it (under the
/// samples) and the outline of the 1-sigma band (over them); sigma = sqrt(sigma2), the spread
/// across the axis. No legend entries: add_mixture_legend adds them once per figure.
/// \throws DataError when the mixture is not 2-D or `axes` does not hold one entry per sample.
void add_mixture(Figure& fig, const Mixture& m, const Eigen::MatrixXd& samples, const AxisCoordinates& axes,
                 int first_colour, double sample_radius);
/// The legend of add_mixture: curved and straight axes, the 1- and 3-sigma bands.
void add_mixture_legend(Figure& fig);

/// One fit's log-likelihood per iteration, as trace_figure draws it.
struct Trace {
  std::string label;
  std::vector<double> mean_log_likelihood;  ///< FitResult::log_likelihood_trace / samples
  /// The trace index of the last iteration of a fuzzy phase (fgmm: details "fuzzy_iterations"),
  /// after which EM took over; none without a switch (gmm, acagmm, fgmm's schedule "only").
  std::optional<int> fuzzy_switch;
  /// fgmm-ceres: the mean log-likelihood after its Ceres refinement, when it refined a component.
  std::optional<double> refined;
};

/// The trace of `fit` on `samples` samples, with the fuzzy->EM switch and the refinement read
/// from FitResult::details.
Trace fit_trace(const FitResult& fit, Eigen::Index samples, std::string label);

/// Mean log-likelihood per sample against the iteration (n = the trace's n-th entry), one curve per
/// trace in palette order: a fuzzy phase dashed, its last iteration marked in the curve's colour, a
/// refinement as a black point one iteration after the trace; x ticks at
/// whole iterations, a y range of at least 0.01 nats.
Figure trace_figure(const std::vector<Trace>& traces, int width, int height);

}  // namespace inklearn::host::plot
