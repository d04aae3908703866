#pragma once
// The classification of certified tension intervals (docs/model.md §11), internal to src/wrench:
// the decision on one segment from its enclosures (tension_certify.cpp, whose cuts bisect where
// it does not decide) and the tight certificates tried before the cuts (certify_tight.cpp). Only
// for files compiled with -frounding-math -ffp-contract=off, run under the upward rounding mode
// (certify::RoundingGuard).
#include "certify_interval.hpp"
#include "vacts/wrench/tension_certify.hpp"

namespace vacts::wrench::certify {

/// The decision of the classification on one segment [a, b] (N) of the range (whose top is
/// `hi`) from the enclosures g of its nc slacks over it (value and derivative; those of a wider
/// segment hold as well) and ga, gb at its ends: true, with seg.kind (and for a boundary
/// seg.constraint and seg.rising) set, where they decide it; false where it must be bisected.
bool decide(int nc, const D* g, const I* ga, const I* gb, double a, double b, double hi,
            double min_width, bool top_of_range, CertifiedSegment& seg);

/// The limit a boundary of slack `constraint` (constraint_slacks' order) gives its piece.
Limit limit_of(int constraint);

/// The jobs whose tight certificates are evaluated in one group of shared batches.
constexpr int kTightJobs = 5;

/// Tries the tight certificates (docs/model.md §11 "Tight certificate") of jobs[0..m) (m <=
/// kTightJobs), their enclosures in shared batches (CableBatch): done[k] where job k's proves its
/// scan's result (found.certified set, found.corrected cleared). Enclosures are counted in
/// found.enclosures either way. `tol`: the tension tolerance (N); `min_width`: the end accuracy.
void certify_tight(const CertifyJob* jobs, int m, double tol, double min_width, bool* done);

}  // namespace vacts::wrench::certify
