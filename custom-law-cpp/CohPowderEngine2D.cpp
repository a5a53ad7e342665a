// CohPowderEngine2D: the step and its forces on the engine's arrays.  The guard's checks and the leapfrog are in
// CohPowderEngine2DMotion.cpp, what it reads from and writes to YADE's containers in CohPowderEngine2DSync.cpp.
#include "CohPowderEngine2D.hpp"
#include "CohPowder.hpp"
#include "PeriStressController2D.hpp"
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <core/Timing.hpp>
#include <algorithm>
#include <cmath>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#ifdef YADE_OPENMP
#include <omp.h>
#endif

namespace yade {

YADE_PLUGIN((CohPowderEngine2D));
CREATE_LOGGER(CohPowderEngine2D);

void CohPowderEngine2D::Disks::resize(long n)
{
	hot.assign(n, Hot {});
	load.assign(n, Load {});
	for (auto* v : { &mass, &inertia, &x0, &y0, &z })
		v->assign(n, 0);
	dofs.assign(n, 0);
	material.assign(n, 0);
	id.assign(n, -1);
}

void CohPowderEngine2D::postLoad(CohPowderEngine2D&)
{
	if (!(skin > 0)) throw std::invalid_argument("CohPowderEngine2D: skin must be > 0 (got " + std::to_string(skin) + ")");
	needRebuild = true;
}

int CohPowderEngine2D::threadCount() const
{
#ifdef YADE_OPENMP
	return threads > 0 ? threads : omp_get_max_threads();
#else
	return 1;
#endif
}

bool CohPowderEngine2D::lastBeforePython() const
{
	if (runUntil >= 0) return scene->iter + 1 >= runUntil;                     // advance(n)
	if (!Omega::instance().isRunning()) return true;                          // O.step()
	if (scene->stopAtTime > 0 && scene->time + 2 * scene->dt >= scene->stopAtTime) return true; // O.run with a time limit
	return !(scene->stopAtIter > scene->iter + 1);                            // O.run(n), or O.run() without end: every step
}

double* CohPowderEngine2D::phase(Phase p) { return TimingInfo::enabled ? &phaseSeconds[p] : nullptr; }

py::dict CohPowderEngine2D::timing()
{
	static const char* names[PHASES] = { "pull", "build", "forces", "cell", "leapfrog", "publish" };
	py::dict           d;
	for (int k = 0; k < PHASES; k++)
		d[names[k]] = phaseSeconds[k];
	phaseSeconds.fill(0);
	return d;
}

void CohPowderEngine2D::action()
{
	const bool record = lastBeforePython();
	try {
		readCell();
		if (!ready || published || scene->iter != lastStep + 1) {
			PhaseTimer t(phase(PULL));
			pull();
		} else if (needRebuild || listExpired()) {
			PhaseTimer t(phase(BUILD));
			rebuild();
		}
		published = false;
		lastStep  = scene->iter;
		Real sxx = 0, syy = 0;
		{
			PhaseTimer t(phase(FORCES));
			forces(record, sxx, syy);
		}
		{
			PhaseTimer t(phase(CELL));
			guardCheck();
			if (controller) controller->drive(Vector2r(sxx, syy) / scene->cell->hSize.determinant());
		}
		PhaseTimer t(phase(LEAPFROG));
		integrate();
	} catch (...) {
		if (ready && !published) publish(false); // what the arrays hold, for Python to see where the run stopped
		throw;
	}
	if (record) {
		PhaseTimer t(phase(PUBLISH));
		publish(true);
	}
}

void CohPowderEngine2D::advance(long n)
{
	if (Omega::instance().isRunning()) throw std::runtime_error("CohPowderEngine2D.advance: the simulation is running (O.run); pause it first");
	const shared_ptr<Scene>& s = Omega::instance().getScene();
	if (std::none_of(s->engines.begin(), s->engines.end(), [this](const shared_ptr<Engine>& e) { return e.get() == this; }))
		throw std::runtime_error("CohPowderEngine2D.advance: this engine is not one of O.engines");
	struct Reset {
		long& until;
		~Reset() { until = -1; }
	} reset { runUntil };
	runUntil = s->iter + n;
	while (s->iter < runUntil)
		s->moveToNextTimeStep();
}

void CohPowderEngine2D::readCell()
{
	cellNow.periodic = scene->isPeriodic;
	if (!scene->isPeriodic) return;
	const Cell&     c = *scene->cell;
	const Matrix3r& h = c.hSize;
	if (h(0, 2) != 0 || h(1, 2) != 0 || h(2, 0) != 0 || h(2, 1) != 0 || c.velGrad(0, 2) != 0 || c.velGrad(1, 2) != 0 || c.velGrad(2, 0) != 0
	    || c.velGrad(2, 1) != 0)
		throw std::runtime_error("CohPowderEngine2D: the periodic cell is not planar (hSize or velGrad couples z with x or y)");
	cellNow.h00 = h(0, 0), cellNow.h01 = h(0, 1), cellNow.h10 = h(1, 0), cellNow.h11 = h(1, 1);
	const Vector3r g0 = c.intrShiftVel(Vector3i(1, 0, 0)), g1 = c.intrShiftVel(Vector3i(0, 1, 0)); // velGrad x the previous hSize
	g00 = g0[0], g10 = g0[1], g01 = g1[0], g11 = g1[1];
	if (ready && !(cellNow.minHeight() > 2 * (rCut + skin)))
		throw std::runtime_error(
		        "CohPowderEngine2D: the periodic cell collapsed: it is " + std::to_string(cellNow.minHeight()) + " across, less than twice the cut-off "
		        + std::to_string(rCut + skin) + " of its Verlet list (2 max r + the law's range + skin)");
}

bool CohPowderEngine2D::listExpired() const
{
	Real sigma = 1;
	if (cellNow.periodic) {
		const planar::Cell2 F = cellNow.times(cell0.inverse()); // the map from the cell at the build to this one
		sigma                 = planar::smallestStretch(F.h00, F.h01, F.h10, F.h11);
	}
	return !planar::listHolds(skin, rCut, sigma, maxMove);
}

// ---------------------------------------------------------------- forces

bool CohPowderEngine2D::activate(Pair& p, long k, Real h)
{
	const long                      nm    = long(materials.size());
	const uint16_t                  param = materialPair[disks.material[p.i] * nm + disks.material[p.j]];
	const cohpowder::PairConstants& c     = params[param];
	if (!(h < 0 || (h < c.d0 && c.f0 > 0))) return false; // not in the law's range: no interaction yet
	const auto full = cohpowder::pairConstants(
	        materials[disks.material[p.i]], materials[disks.material[p.j]], disks.mass[p.i], disks.mass[p.j], disks.inertia[p.i],
	        disks.inertia[p.j]);
	p.param    = param;
	p.cn       = full.cn;
	p.ft       = 0;
	p.gapRate  = 0;
	p.flags    = ACTIVE;
	ct[k]      = full.ct;
	cr[k]      = full.cr;
	rolling[k] = 0;
	born[k]    = scene->iter;
	return true;
}

void CohPowderEngine2D::distances(Geometry* geo, long n)
{
	long k = 0;
#ifdef __SSE2__
	const __m128d one = _mm_set1_pd(1.0);
	for (; k + 1 < n; k += 2) {
		const __m128d d = _mm_sqrt_pd(_mm_set_pd(geo[k + 1].d, geo[k].d)), inv = _mm_div_pd(one, d);
		_mm_storel_pd(&geo[k].d, d), _mm_storeh_pd(&geo[k + 1].d, d);
		_mm_storel_pd(&geo[k].inv, inv), _mm_storeh_pd(&geo[k + 1].inv, inv);
	}
#endif
	for (; k < n; k++) {
		geo[k].d   = sqrt(geo[k].d);
		geo[k].inv = 1 / geo[k].d;
	}
}

template <bool Roll, bool Visc, bool Rec> void CohPowderEngine2D::pairLoop(long p0, long p1, Disks::Load* load, Real& sxx, Real& syy)
{
	const Real                   dt  = scene->dt;
	const Disks::Hot* __restrict hot = disks.hot.data();
	const planar::Cell2&         h   = cellNow;
	Geometry* __restrict         geo = geometry.data();
	// the branches and distances first, in loops of their own: their iterations are independent, so that the processor
	// overlaps the square roots and divisions (two at a time where SSE2 is), which the law's loop would wait for one
	// pair after the other
	for (long k = p0; k < p1; k++) {
		const Pair&       p = pairs[k];
		const Disks::Hot &a = hot[p.i], &b = hot[p.j];
		Real              dx = b.x - a.x, dy = b.y - a.y; // the branch from i to j's image
		if (p.cx | p.cy) dx += h.h00 * p.cx + h.h01 * p.cy, dy += h.h10 * p.cx + h.h11 * p.cy;
		geo[k].dx = dx, geo[k].dy = dy, geo[k].d = dx * dx + dy * dy;
	}
	distances(geo + p0, p1 - p0);
	Real sx = 0, sy = 0;
	for (long k = p0; k < p1; k++) {
		Pair&             p = pairs[k];
		const Geometry&   g = geo[k];
		const Disks::Hot &a = hot[p.i], &b = hot[p.j];
		const Real        rSum = a.r + b.r, gap = g.d - rSum;
		if (!(p.flags & ACTIVE)) {
			if (gap >= rangeMax * (1 + 1e-9) + rSum * 1e-9) continue; // beyond any pair's range (the law decides at its edge)
			if (!activate(p, k, gap)) continue;
		}
		cohpowder::PairConstants c = params[p.param];
		c.cn                       = p.cn;
		c.ct                       = Visc ? ct[k] : 0;
		c.cr                       = Visc ? cr[k] : 0;
		const Real nx = g.dx * g.inv, ny = g.dy * g.inv, tx = -ny, ty = nx; // n from i to j, t = e_z x n
		Real       dvx = b.vx - a.vx, dvy = b.vy - a.vy;
		if (p.cx | p.cy) dvx += g00 * p.cx + g01 * p.cy, dvy += g10 * p.cx + g11 * p.cy; // the image's velocity
		const Real dut = cohpowder::planarShearIncrement(rSum * g.inv, tx * dvx + ty * dvy, a.r, b.r, a.w, b.w, dt);
		cohpowder::PairMemory mem { p.ft, Roll ? rolling[k] : 0, p.gapRate, bool(p.flags & CONTACT) };
		cohpowder::PairLoad   out;
		if (!cohpowder::pairStep(c, gap, nx * dvx + ny * dvy, dut, (b.w - a.w) * dt, dt, a.r, b.r, mem, out)) {
			p.flags = 0; // out of range: the interaction ends (its YADE one, if any, is erased at the next publish)
			continue;
		}
		p.ft      = mem.ft;
		p.gapRate = mem.gapRate;
		p.flags   = mem.contact ? (ACTIVE | CONTACT) : ACTIVE;
		if (Roll) rolling[k] = mem.rolling;
		const Real fn = out.fN.total(), tt = out.tangentialTotal();
		const Real fX = fn * nx + tt * tx, fY = fn * ny + tt * ty; // on j
		Disks::Load &li = load[p.i], &lj = load[p.j];
		lj.fx += fX;
		lj.fy += fY;
		li.fx -= fX;
		li.fy -= fY;
		li.tz += out.torque1;
		lj.tz += out.torque2;
		sx -= fX * g.dx; // DiagonalStressCb's F_x b_x, b = x_i - x_j - shift
		sy -= fY * g.dy;
		if (Rec) {
			const Real arm = a.r + gap / 2;
			records[k]     = Record { gap,          nx,           ny,           dut,           a.x + arm * nx,     a.y + arm * ny,   out.fN.elastic,
                                          out.fN.adhesive, out.fN.viscous, out.ftViscous, out.rollingViscous, out.tang.yielded, out.roll.yielded };
		}
	}
	sxx += sx;
	syy += sy;
}

void CohPowderEngine2D::forces(bool record, Real& sxx, Real& syy)
{
	const long M = long(pairs.size()), N = disks.size();
	if (record) records.assign(M, Record());
	geometry.resize(M);
	const int T = threadCount();
	if (T + 1 != long(threadStart.size())) setThreadRanges();
	auto run = [&](long p0, long p1, Disks::Load* load, Real& sx, Real& sy) {
		switch ((rollingOn ? 4 : 0) + (viscousOn ? 2 : 0) + (record ? 1 : 0)) {
			case 0: pairLoop<false, false, false>(p0, p1, load, sx, sy); break;
			case 1: pairLoop<false, false, true>(p0, p1, load, sx, sy); break;
			case 2: pairLoop<false, true, false>(p0, p1, load, sx, sy); break;
			case 3: pairLoop<false, true, true>(p0, p1, load, sx, sy); break;
			case 4: pairLoop<true, false, false>(p0, p1, load, sx, sy); break;
			case 5: pairLoop<true, false, true>(p0, p1, load, sx, sy); break;
			case 6: pairLoop<true, true, false>(p0, p1, load, sx, sy); break;
			default: pairLoop<true, true, true>(p0, p1, load, sx, sy);
		}
	};
	if (T == 1) {
		buffers.clear();
		std::fill(disks.load.begin(), disks.load.end(), Disks::Load {});
		run(0, M, disks.load.data(), sxx, syy);
		return;
	}
	buffers.resize(T);
	partial.assign(2 * T, 0);
#ifdef YADE_OPENMP
#pragma omp parallel num_threads(T)
	{
		const int t = omp_get_thread_num();
		auto&     own = t == 0 ? disks.load : buffers[t]; // threads but the first sum into buffers of their own
		own.assign(N, Disks::Load {});
		run(threadStart[t], threadStart[t + 1], own.data(), partial[2 * t], partial[2 * t + 1]);
	}
#endif
	for (int t = 0; t < T; t++) // in thread order: deterministic for T
		sxx += partial[2 * t], syy += partial[2 * t + 1];
}

void CohPowderEngine2D::setThreadRanges()
{
	const int  T = threadCount();
	const long N = disks.size();
	threadStart.assign(T + 1, long(pairs.size()));
	threadStart[0] = 0;
	for (int t = 1; t < T; t++) {
		const long first = N * t / T; // thread t takes the pairs whose first disk is in [N t / T, N (t + 1) / T)
		threadStart[t]   = std::lower_bound(pairs.begin(), pairs.end(), first, [](const Pair& p, long i) { return p.i < i; }) - pairs.begin();
	}
}

py::dict CohPowderEngine2D::memory() const
{
	const long perDisk = sizeof(Disks::Hot) + sizeof(Disks::Load) * std::max<long>(1, long(buffers.size())) + 5 * sizeof(Real) + sizeof(uint8_t)
	        + sizeof(uint16_t) + sizeof(Body::id_t);
	const long hot     = sizeof(Pair) + (rollingOn ? sizeof(Real) : 0) + (viscousOn ? 2 * sizeof(Real) : 0);
	const long perPair = sizeof(Pair) + 3 * sizeof(Real) + sizeof(long) + sizeof(shared_ptr<Interaction>);
	py::dict   d;
	d["disk"]     = perDisk;
	d["pair"]     = perPair;
	d["pairHot"]  = hot;
	d["disks"]    = disks.size();
	d["pairs"]    = long(pairs.size());
	d["total"]    = perDisk * disks.size() + perPair * long(pairs.size());
	d["forceLoop"] = long(sizeof(Disks::Hot) + sizeof(Disks::Load)) * disks.size() + hot * long(pairs.size());
	return d;
}

} // namespace yade
