// CohPowderEngine2D: the guard's checks on the engine's arrays, and the leapfrog of NewtonIntegrator2D in the plane.
#include "CohPowder.hpp"
#include "CohPowderEngine2D.hpp"
#include <core/Scene.hpp>
#include <cmath>
#ifdef YADE_OPENMP
#include <omp.h>
#endif

namespace yade {

namespace {
	//! NewtonIntegrator's cundallDamp2nd on one component: a shrinks by 1 - d sign(a (v + dt a / 2))
	inline Real cundall(Real d, Real dt, Real v, Real a) { return a * (1 - d * math::sign(a * (v + 0.5 * dt * a))); }
}

void CohPowderEngine2D::guardCheck()
{
	if (!guard || (guard->lastCheck >= 0 && scene->iter - guard->lastCheck < guard->checkPeriod)) return;
	guard->lastCheck = scene->iter;
	const bool     cellOk = !scene->isPeriodic || (scene->cell->hSize.allFinite() && scene->cell->hSize.determinant() > 0);
	const Matrix3r L      = scene->isPeriodic ? scene->cell->velGrad : Matrix3r::Zero();
	Real           kinetic = 0;
	Body::id_t     bad     = -1;
	for (long k = 0; k < disks.size() && cellOk; k++) {
		const Real x = disks.hot[k].x, y = disks.hot[k].y, vx = disks.hot[k].vx, vy = disks.hot[k].vy, w = disks.hot[k].w;
		if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(w)) {
			bad = disks.id[k];
			break;
		}
		const Real ux = vx - (L(0, 0) * x + L(0, 1) * y + L(0, 2) * disks.z[k]), uy = vy - (L(1, 0) * x + L(1, 1) * y + L(1, 2) * disks.z[k]);
		kinetic += 0.5 * (disks.mass[k] * (ux * ux + uy * uy) + disks.inertia[k] * w * w);
	}
	guard->motionVerdict(cellOk, bad, kinetic, disks.size());
}

void CohPowderEngine2D::integrate()
{
	Cell&      cell = *scene->cell;
	const Real dt   = scene->dt;
	if (cell.velGradChanged || cell.nextVelGrad != Matrix3r::Zero()) { // NewtonIntegrator: a velGrad set from Python, deferred
		cell.velGrad        = cell.nextVelGrad;
		cell.velGradChanged = 0;
		cell.nextVelGrad    = Matrix3r::Zero();
	}
	const bool     periodic = scene->isPeriodic;
	const Matrix3r dL       = cell.velGrad - prevVelGrad;
	const Matrix3r& L       = prevVelGrad;
	Leapfrog c { dt, damping, -0.5 * (dL(0, 1) - dL(1, 0)), L(0, 0), L(0, 1), L(1, 0), L(1, 1), dL(0, 0), dL(0, 1), dL(1, 0), dL(1, 1), 1, 0, 0, 1,
		     periodic, periodic && cell.homoDeform, periodic && cell.homoDeform > 1, damping != 0 };
	if (periodic) { // the map from the cell at the list build to the next step's (Cell::integrateAndUpdate), for the list's bound
		const Matrix3r      h = cell.hSize + (dt * cell.velGrad) * cell.hSize;
		const planar::Cell2 F = planar::Cell2 { true, h(0, 0), h(0, 1), h(1, 0), h(1, 1) }.times(cell0.inverse());
		c.f00 = F.h00, c.f01 = F.h01, c.f10 = F.h10, c.f11 = F.h11;
	}
	const long N = disks.size();
	const int  T = threadCount();
	Real       moveSq = 0;
	if (T == 1) moveSq = leapfrog(0, N, c);
	else {
#ifdef YADE_OPENMP
#pragma omp parallel num_threads(T) reduction(max : moveSq)
		{
			const int t = omp_get_thread_num();
			moveSq      = leapfrog(N * t / T, N * (t + 1) / T, c);
		}
#endif
	}
	maxMove = sqrt(moveSq);
	if (periodic) prevVelGrad = cell.prevVelGrad = cell.velGrad;
}

Real CohPowderEngine2D::leapfrog(long k0, long k1, const Leapfrog& c)
{
	Disks::Hot* __restrict  hot  = disks.hot.data();
	Disks::Load* __restrict load = disks.load.data();
	const uint8_t*          dofs = disks.dofs.data();
	const Real *            x0 = disks.x0.data(), *y0 = disks.y0.data();
	const int               T    = int(buffers.size());
	const Real              dt   = c.dt;
	Real                    moveSq = 0;
	for (long k = k0; k < k1; k++) {
		Disks::Load& l = load[k];
		for (int t = 1; t < T; t++) { // the other threads' sums, in thread order
			const Disks::Load& b = buffers[t][k];
			l.fx += b.fx, l.fy += b.fy, l.tz += b.tz;
		}
		Disks::Hot&   s  = hot[k];
		const uint8_t f  = dofs[k];
		Real          vx = s.vx, vy = s.vy, w = s.w;
		const Real    x = s.x, y = s.y;
		if (!(f & BLOCK_ALL)) { // NewtonIntegrator2D::integrate, in the plane
			Real ax = (f & BLOCK_X) ? 0 : l.fx * s.invMass, ay = (f & BLOCK_Y) ? 0 : l.fy * s.invMass, aw = (f & BLOCK_RZ) ? 0 : l.tz * s.invInertia;
			if (c.damped && (f & DAMPED)) { // on the velocity relative to the cell's affine field
				const Real ux = c.periodic ? vx - (c.L00 * x + c.L01 * y) : vx, uy = c.periodic ? vy - (c.L10 * x + c.L11 * y) : vy;
				ax = cundall(c.damping, dt, ux, ax);
				ay = cundall(c.damping, dt, uy, ay);
				aw = cundall(c.damping, dt, w, aw);
			}
			if (c.convective) {
				ax += c.L00 * vx + c.L01 * vy;
				ay += c.L10 * vx + c.L11 * vy;
			}
			vx += dt * ax;
			vy += dt * ay;
			w += dt * aw;
		} else if (c.convective) {
			const Real cx = c.L00 * vx + c.L01 * vy, cy = c.L10 * vx + c.L11 * vy;
			vx += dt * cx;
			vy += dt * cy;
		}
		if (c.homo) {
			vx += c.dL00 * x + c.dL01 * y;
			vy += c.dL10 * x + c.dL11 * y;
			w += c.dSpin;
		}
		s.x = x + vx * dt, s.y = y + vy * dt;
		s.vx = vx, s.vy = vy, s.w = w;
		const Real ux = s.x - (c.f00 * x0[k] + c.f01 * y0[k]), uy = s.y - (c.f10 * x0[k] + c.f11 * y0[k]);
		moveSq        = math::max(moveSq, ux * ux + uy * uy);
	}
	return moveSq;
}

} // namespace yade
