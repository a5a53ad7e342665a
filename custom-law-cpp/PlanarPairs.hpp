// The neighbour search of CohPowderEngine2D, on plain arrays: every pair of disks whose perimeters are
// closer than `extra` (the law's range plus a Verlet skin), in a periodic cell of the plane or in open
// space, by a cell list (bins no narrower than the largest cut-off), and the bound that tells when such a
// list must be built again.  Nothing here knows YADE's scene.
//
// Positions are YADE's: not wrapped into the periodic cell.  A pair (i, j), i < j, holds the image
// c = (cx, cy) of j for which x_j + H c - x_i is the branch from i to j (YADE's Interaction.cellDist),
// H = [a1 a2] the cell's base vectors as columns.
#pragma once

#include <lib/base/Math.hpp>
#include <cstdint>
#include <vector>

namespace yade {
namespace planar {

	//! The cell of the plane: base vectors as the columns of h [L]; periodic false: open space
	struct Cell2 {
		bool periodic = false;
		Real h00 = 0, h01 = 0, h10 = 0, h11 = 0;
		Real det() const { return h00 * h11 - h01 * h10; }
		//! the distances between opposite sides [L]: across a2 (the width along a1) and across a1
		Real height1() const { return math::abs(det()) / sqrt(h01 * h01 + h11 * h11); }
		Real height2() const { return math::abs(det()) / sqrt(h00 * h00 + h10 * h10); }
		Real minHeight() const { return math::min(height1(), height2()); }
		//! the inverse matrix, and the product of this one by m (as matrices; `periodic` is this one's)
		Cell2 inverse() const
		{
			const Real d = det();
			return Cell2 { periodic, h11 / d, -h01 / d, -h10 / d, h00 / d };
		}
		Cell2 times(const Cell2& m) const
		{
			return Cell2 { periodic, h00 * m.h00 + h01 * m.h10, h00 * m.h01 + h01 * m.h11, h10 * m.h00 + h11 * m.h10, h10 * m.h01 + h11 * m.h11 };
		}
	};

	//! A pair of disks and the image of the second (see the file's head)
	struct Candidate {
		int32_t i, j;
		int32_t cx, cy;
	};

	/*! Every pair (i < j) of the n disks at x, y with radii r whose distance is below r_i + r_j + extra, in the
	    image of j nearest to i, into out, sorted by (i, j).  The periodic cell must be wider than
	    2 (2 max r + extra) across both pairs of sides (then one image of a pair at most is that close):
	    false otherwise, and out is empty.                                                                  */
	bool neighbourPairs(const Real* x, const Real* y, const Real* r, long n, const Cell2& cell, Real extra, std::vector<Candidate>& out);

	/*! The smallest singular value of the 2x2 matrix [[a, b], [c, d]]: the largest factor by which it shortens a vector. */
	Real smallestStretch(Real a, Real b, Real c, Real d);

	/*! Whether a list built with skin `skin` for pair cut-offs up to rCut [L] is still complete: no pair outside it can
	    have come within its cut-off if the cell's map since the build, F = H H0^-1, shortens no vector by more than
	    its smallest stretch sigma, and no disk has moved by more than maxMove [L] from where that map takes its
	    position at the build.  A pair at |d0| >= R + skin then has |d| >= sigma (R + skin) - 2 maxMove, above R
	    while sigma' skin - (1 - sigma') rCut - 2 maxMove > 0, sigma' = min(sigma, 1) (kept with a margin of 1% of
	    the skin for rounding).                                                                             */
	inline bool listHolds(Real skin, Real rCut, Real sigma, Real maxMove)
	{
		const Real s = math::min(sigma, Real(1));
		return s * skin - (1 - s) * rCut - 2 * maxMove > 0.01 * skin;
	}

} // namespace planar
} // namespace yade
