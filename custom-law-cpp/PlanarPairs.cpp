#include "PlanarPairs.hpp"
#include <algorithm>

namespace yade {
namespace planar {

	namespace {
		//! The bins of a cell list: disks sorted by bin, CSR-style
		struct Bins {
			int              n1 = 1, n2 = 1;
			std::vector<int> start, disks; //!< bin b holds disks[start[b] .. start[b+1])
			std::vector<int> of;           //!< the bin of each disk
			void             fill(long n)
			{
				start.assign(n1 * n2 + 1, 0);
				for (long k = 0; k < n; k++)
					start[of[k] + 1]++;
				for (int b = 0; b < n1 * n2; b++)
					start[b + 1] += start[b];
				disks.resize(n);
				std::vector<int> next(start.begin(), start.end() - 1);
				for (long k = 0; k < n; k++)
					disks[next[of[k]]++] = int(k);
			}
		};

		int binOf(Real t, int nb) { return math::max(0, math::min(nb - 1, int(t * nb))); }

		//! Whether j's image c is within r_i + r_j + extra of i; the test of the step itself (x_j + H c - x_i)
		inline bool close(const Real* x, const Real* y, const Real* r, int i, int j, int cx, int cy, const Cell2& h, Real extra)
		{
			const Real dx = x[j] + (h.h00 * cx + h.h01 * cy) - x[i], dy = y[j] + (h.h10 * cx + h.h11 * cy) - y[i];
			const Real lim = r[i] + r[j] + extra;
			return dx * dx + dy * dy < lim * lim;
		}

		void sortByJ(std::vector<Candidate>& out, size_t from)
		{
			std::sort(out.begin() + from, out.end(), [](const Candidate& a, const Candidate& b) { return a.j < b.j; });
		}
	}

	Real smallestStretch(Real a, Real b, Real c, Real d)
	{
		const Real s = a * a + b * b + c * c + d * d, det = a * d - b * c;
		const Real disc = math::max(Real(0), s * s - 4 * det * det);
		return sqrt(math::max(Real(0), (s - sqrt(disc)) / 2));
	}

	bool neighbourPairs(const Real* x, const Real* y, const Real* r, long n, const Cell2& cell, Real extra, std::vector<Candidate>& out)
	{
		out.clear();
		if (n < 2) return true;
		const Real rMax = *std::max_element(r, r + n);
		const Real cut  = 2 * rMax + extra; // no pair of the list is farther apart
		// each disk's fractional coordinates, split into the cell it lies in (fl) and where in it (t, in [0, 1))
		std::vector<long> fl1(n, 0), fl2(n, 0);
		std::vector<Real> t1(n), t2(n);
		Bins              bins;
		if (cell.periodic) {
			if (!(cell.minHeight() > 2 * cut)) return false;
			const Cell2 inv = cell.inverse();
			for (long k = 0; k < n; k++) {
				const Real s1 = inv.h00 * x[k] + inv.h01 * y[k], s2 = inv.h10 * x[k] + inv.h11 * y[k];
				fl1[k] = long(std::floor(s1));
				fl2[k] = long(std::floor(s2));
				t1[k]  = s1 - Real(fl1[k]);
				t2[k]  = s2 - Real(fl2[k]);
			}
			bins.n1 = int(math::min(Real(4096), std::floor(cell.height1() / cut)));
			bins.n2 = int(math::min(Real(4096), std::floor(cell.height2() / cut)));
		} else {
			const Real x0 = *std::min_element(x, x + n), x1 = *std::max_element(x, x + n);
			const Real y0 = *std::min_element(y, y + n), y1 = *std::max_element(y, y + n);
			bins.n1 = int(math::max(Real(1), math::min(Real(4096), std::floor((x1 - x0) / cut))));
			bins.n2 = int(math::max(Real(1), math::min(Real(4096), std::floor((y1 - y0) / cut))));
			for (long k = 0; k < n; k++) {
				t1[k] = x1 > x0 ? (x[k] - x0) / (x1 - x0) : 0;
				t2[k] = y1 > y0 ? (y[k] - y0) / (y1 - y0) : 0;
			}
		}
		const bool wrap = cell.periodic;
		if (wrap && (bins.n1 < 3 || bins.n2 < 3)) { // neighbouring bins would coincide: every pair, each image
			for (int i = 0; i < n; i++)
				for (int j = i + 1; j < n; j++)
					for (int w1 = -1; w1 <= 1; w1++)
						for (int w2 = -1; w2 <= 1; w2++) {
							const int cx = int(w1 + fl1[i] - fl1[j]), cy = int(w2 + fl2[i] - fl2[j]);
							if (close(x, y, r, i, j, cx, cy, cell, extra)) out.push_back({ i, j, cx, cy });
						}
			return true;
		}
		bins.of.resize(n);
		for (long k = 0; k < n; k++)
			bins.of[k] = binOf(t1[k], bins.n1) * bins.n2 + binOf(t2[k], bins.n2);
		bins.fill(n);
		for (int i = 0; i < n; i++) {
			const size_t from = out.size();
			const int    b1 = bins.of[i] / bins.n2, b2 = bins.of[i] % bins.n2;
			for (int d1 = -1; d1 <= 1; d1++)
				for (int d2 = -1; d2 <= 1; d2++) {
					int c1 = b1 + d1, c2 = b2 + d2, w1 = 0, w2 = 0; // the neighbouring bin, and the image it is in
					if (wrap) {
						if (c1 < 0) c1 += bins.n1, w1 = -1;
						else if (c1 >= bins.n1) c1 -= bins.n1, w1 = 1;
						if (c2 < 0) c2 += bins.n2, w2 = -1;
						else if (c2 >= bins.n2) c2 -= bins.n2, w2 = 1;
					} else if (c1 < 0 || c1 >= bins.n1 || c2 < 0 || c2 >= bins.n2)
						continue;
					const int b = c1 * bins.n2 + c2;
					for (int k = bins.start[b]; k < bins.start[b + 1]; k++) {
						const int j = bins.disks[k];
						if (j <= i) continue;
						const int cx = int(w1 + fl1[i] - fl1[j]), cy = int(w2 + fl2[i] - fl2[j]);
						if (close(x, y, r, i, j, cx, cy, cell, extra)) out.push_back({ i, j, cx, cy });
					}
				}
			sortByJ(out, from);
		}
		return true;
	}

} // namespace planar
} // namespace yade
