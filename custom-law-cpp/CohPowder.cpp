#include "CohPowder.hpp"
#include "CohPowderEngine2D.hpp"
#include "CohPowderLaw.hpp"
#include <core/InteractionLoop.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <pkg/common/Bo1_Aabb.hpp>
#include <pkg/common/Collider.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/dem/Ig2_Sphere_Sphere_ScGeom.hpp>
#include <sstream>

namespace yade {

YADE_PLUGIN((CohPowderMat)(CohPowderPhys)(Ip2_CohPowderMat_CohPowderMat_CohPowderPhys)(Law2_ScGeom_CohPowderPhys_Planar)(CohPowderLaw)(CohPowderGuard));

namespace {
	// runtime_error: YADE's simulation loop passes it on to Python as a RuntimeError
	[[noreturn]] void refuse(const std::string& who, const std::string& what) { throw std::runtime_error(who + ": " + what); }
	std::string str(Real x)
	{
		std::ostringstream o;
		o << x;
		return o.str();
	}
}

// ---------------------------------------------------------------- material

void CohPowderMat::postLoad(CohPowderMat&)
{
	auto refuse = [](const std::string& what) { throw std::invalid_argument("CohPowderMat: " + what); }; // ValueError in Python
	if (!(kn > 0)) refuse("kn must be > 0 (got " + str(kn) + ")");
	if (!(kt >= 0)) refuse("kt must be >= 0 (got " + str(kt) + ")");
	if (!(mu >= 0)) refuse("mu must be >= 0 (got " + str(mu) + ")");
	if (!(f0 >= 0)) refuse("f0 must be >= 0 (got " + str(f0) + ")");
	if (!(d0 > 0)) refuse("d0 must be > 0 (got " + str(d0) + ")");
	if (!(eN > 0 && eN <= 1)) refuse("eN must be in (0, 1] (got " + str(eN) + ")");
	if (!(kr >= 0)) refuse("kr must be >= 0 (got " + str(kr) + ")");
	if (!(muR >= 0)) refuse("muR must be >= 0 (got " + str(muR) + ")");
	if (!(zetaT >= 0)) refuse("zetaT must be >= 0 (got " + str(zetaT) + ")");
	if (!(zetaR >= 0)) refuse("zetaR must be >= 0 (got " + str(zetaR) + ")");
	if (!(density > 0)) refuse("density must be > 0 (got " + str(density) + ")");
}

// ---------------------------------------------------------------- Ip2

cohpowder::MaterialValues CohPowderMat::values() const { return { kn, kt, mu, f0, d0, eN, kr, muR, zetaT, zetaR }; }

void Ip2_CohPowderMat_CohPowderMat_CohPowderPhys::go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& I)
{
	if (I->phys) return;
	const State& s1   = *Body::byId(I->getId1(), scene)->state;
	const State& s2   = *Body::byId(I->getId2(), scene)->state;
	const auto   c    = cohpowder::pairConstants(
                static_cast<const CohPowderMat&>(*m1).values(), static_cast<const CohPowderMat&>(*m2).values(), s1.mass, s2.mass, s1.inertia[2], s2.inertia[2]);
	auto phys = shared_ptr<CohPowderPhys>(new CohPowderPhys);
	phys->setConstants(c);
	I->phys = phys;
}

void CohPowderPhys::setConstants(const cohpowder::PairConstants& c)
{
	kn                     = c.kn;
	ks                     = c.kt;
	tangensOfFrictionAngle = c.mu;
	f0                     = c.f0;
	d0                     = c.d0;
	cn                     = c.cn;
	ct                     = c.ct;
	cr                     = c.cr;
	kr                     = c.kr;
	muR                    = c.muR;
}

cohpowder::PairConstants CohPowderPhys::constants() const { return { kn, ks, tangensOfFrictionAngle, f0, d0, cn, ct, cr, kr, muR }; }

// ---------------------------------------------------------------- Law2

bool Law2_ScGeom_CohPowderPhys_Planar::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	const State& s1 = *Body::byId(I->getId1(), scene)->state;
	const State& s2 = *Body::byId(I->getId2(), scene)->state;
	Load         load;
	if (!apply(static_cast<const ScGeom&>(*ig), static_cast<CohPowderPhys&>(*ip), *I, s1.vel, s2.vel, s1.angVel[2], s2.angVel[2], load))
		return false;
	load.addTo(scene->forces, I->getId1(), I->getId2());
	return true;
}

void Law2_ScGeom_CohPowderPhys_Planar::Load::addTo(ForceContainer& forces, Body::id_t id1, Body::id_t id2) const
{
	forces.addForce(id1, -force);
	forces.addForce(id2, force);
	forces.addTorque(id1, Vector3r(0, 0, torque1));
	forces.addTorque(id2, Vector3r(0, 0, torque2));
}

bool Law2_ScGeom_CohPowderPhys_Planar::apply(
        const ScGeom& geom, CohPowderPhys& phys, const Interaction& I, const Vector3r& v1, const Vector3r& v2, Real w1, Real w2, Load& load)
{
	const Real      h = -geom.penetrationDepth;
	const Vector3r& n = geom.normal;
	const Vector3r  t(-n[1], n[0], 0); // e_z x n
	Real            u = 0;             // the relative normal velocity at t - dt/2 (leapfrog), which only the dashpot reads
	if (h < 0 && phys.cn > 0) {
		Vector3r dv = v2 - v1;
		if (scene->isPeriodic) dv += scene->cell->intrShiftVel(I.cellDist);
		u = n.dot(dv);
	}
	cohpowder::PairMemory mem { phys.ft, phys.rollingMoment, phys.gapRate, phys.isContact };
	cohpowder::PairLoad   out;
	if (!cohpowder::pairStep(phys.constants(), h, u, geom.shearIncrement().dot(t), (w2 - w1) * scene->dt, scene->dt, geom.radius1, geom.radius2, mem, out))
		return false; // out of range: erase (Ig2 keeps real interactions otherwise)
	phys.setState(h, mem, out);
	phys.normalForce = phys.fn * n;
	phys.shearForce  = out.tangentialTotal() * t;
	load.force       = phys.normalForce + phys.shearForce; // on body 2
	load.torque1     = out.torque1;
	load.torque2     = out.torque2;
	return true;
}

void CohPowderPhys::setState(Real h, const cohpowder::PairMemory& mem, const cohpowder::PairLoad& out)
{
	gap            = h;
	isContact      = mem.contact;
	gapRate        = mem.gapRate;
	fnElastic      = out.fN.elastic;
	fnAdhesive     = out.fN.adhesive;
	fnViscous      = out.fN.viscous;
	fn             = out.fN.total();
	ft             = mem.ft;
	isSliding      = out.tang.yielded;
	rollingMoment  = mem.rolling;
	isRolling      = out.roll.yielded;
	ftViscous      = out.ftViscous;
	rollingViscous = out.rollingViscous;
}

// ---------------------------------------------------------------- plain equations for Python

py::tuple CohPowderLaw::normalForce(Real h, Real hDot, Real kn, Real f0, Real d0, Real cn)
{
	const auto f = cohpowder::normalForce(h, hDot, kn, f0, d0, cn);
	return py::make_tuple(f.elastic, f.adhesive, f.viscous);
}
py::tuple CohPowderLaw::tangentialForce(Real t, Real kt, Real dut, Real mu, Real fnElastic)
{
	const auto s = cohpowder::tangentialForce(t, kt, dut, mu, fnElastic);
	return py::make_tuple(s.value, s.yielded);
}
py::tuple CohPowderLaw::rollingMoment(Real g, Real kr, Real dtheta, Real muR, Real fnElastic)
{
	const auto s = cohpowder::rollingMoment(g, kr, dtheta, muR, fnElastic);
	return py::make_tuple(s.value, s.yielded);
}
Real CohPowderLaw::dampingCoefficient(Real eN, Real reducedMass, Real kn) { return cohpowder::dampingCoefficient(eN, reducedMass, kn); }
Real CohPowderLaw::dampingRatio(Real e) { return cohpowder::dampingRatio(e); }
Real CohPowderLaw::viscousCoefficient(Real zeta, Real mass, Real k) { return cohpowder::viscousCoefficient(zeta, mass, k); }
Real CohPowderLaw::maxStiffness(Real kn, Real kt, Real kr, Real rMin) { return cohpowder::maxStiffness(kn, kt, kr, rMin); }
Real CohPowderLaw::timeStep(Real safety, Real mMin, Real rMin, Real kn, Real kt, Real kr) { return cohpowder::timeStep(safety, mMin, rMin, kn, kt, kr); }

// ---------------------------------------------------------------- guard

void CohPowderGuard::action()
{
	for (const auto& e : scene->engines) // a CohPowderEngine2D runs the checks itself, on its own arrays (checkScene, motionVerdict)
		if (!e->dead && dynamic_cast<const CohPowderEngine2D*>(e.get())) return;
	if (lastCheck >= 0 && scene->iter - lastCheck < checkPeriod) return;
	lastCheck = scene->iter;
	checkScene();
	checkMotion();
}

void CohPowderGuard::checkScene()
{
	const std::string who = "CohPowderGuard";
	Real              mMin = std::numeric_limits<Real>::infinity(), rMin = mMin, knMax = 0, ktMax = 0, krMax = 0, d0Max = 0;
	bool              adhesive = false, first = true;
	Real              z0       = 0;
	const unsigned    planar   = State::DOF_Z | State::DOF_RX | State::DOF_RY;
	for (const auto& b : *scene->bodies) {
		if (!b) continue;
		const auto* mat = dynamic_cast<const CohPowderMat*>(b->material.get());
		if (!mat) continue;
		const auto* sphere = dynamic_cast<const Sphere*>(b->shape.get());
		const auto  id     = std::to_string(b->getId());
		if (!sphere) refuse(who, "body " + id + " has a CohPowderMat but is not a Sphere (a disk)");
		const State& s = *b->state;
		const Real   r = sphere->radius;
		if ((s.blockedDOFs & planar) != planar) refuse(who, "body " + id + " is not constrained to the xy plane: its blockedDOFs must include 'zXY'");
		if (first) z0 = s.pos[2];
		first = false;
		if (math::abs(s.pos[2] - z0) > 1e-9 * r) refuse(who, "body " + id + " lies off the plane z = " + str(z0));
		const Real diskMass = mat->density * Mathr::PI * r * r;
		if (math::abs(s.mass - diskMass) > 1e-9 * diskMass)
			refuse(who, "body " + id + " has mass " + str(s.mass) + ", not the disk mass density*pi*r^2 = " + str(diskMass));
		const Real diskInertia = s.mass * r * r / 2;
		if (math::abs(s.inertia[2] - diskInertia) > 1e-9 * diskInertia)
			refuse(who, "body " + id + " has inertia " + str(s.inertia[2]) + " about z, not the disk inertia m r^2/2 = " + str(diskInertia));
		mMin = math::min(mMin, s.mass);
		rMin = math::min(rMin, r);
		knMax = math::max(knMax, mat->kn);
		ktMax = math::max(ktMax, mat->kt);
		if (mat->muR > 0) krMax = math::max(krMax, mat->kr);
		if (mat->f0 > 0) {
			adhesive = true;
			d0Max    = math::max(d0Max, mat->d0);
		}
	}
	if (first) return; // no body of this law
	const Real kMax = cohpowder::maxStiffness(knMax, ktMax, krMax, rMin);
	timeStepRule    = sqrt(mMin / kMax);
	if (!(scene->dt <= maxSafety * timeStepRule))
		refuse(who,
		       "time step " + str(scene->dt) + " breaks the rule dt <= " + str(maxSafety) + " sqrt(m_min/K_max) = " + str(maxSafety * timeStepRule)
		               + " (m_min = " + str(mMin) + ", K_max = " + str(kMax) + "; see CohPowderLaw.timeStep)");

	if (!adhesive) return;
	const Real needed = 1 + d0Max / (2 * rMin);
	for (const auto& e : scene->engines) {
		if (const auto* loop = dynamic_cast<const InteractionLoop*>(e.get())) {
			for (const auto& f : loop->geomDispatcher->functors)
				if (const auto* ig2 = dynamic_cast<const Ig2_Sphere_Sphere_ScGeom*>(f.get()))
					if (ig2->interactionDetectionFactor < needed)
						refuse(who,
						       "adhesion range D0 = " + str(d0Max) + " needs Ig2_Sphere_Sphere_ScGeom.interactionDetectionFactor >= 1 + D0/(2 r_min) = "
						               + str(needed) + " (got " + str(ig2->interactionDetectionFactor) + ")");
		}
		if (const auto* collider = dynamic_cast<const Collider*>(e.get())) {
			for (const auto& f : collider->boundDispatcher->functors)
				if (const auto* bo1 = dynamic_cast<const Bo1_Sphere_Aabb*>(f.get()))
					if (bo1->aabbEnlargeFactor < needed)
						refuse(who,
						       "adhesion range D0 = " + str(d0Max) + " needs Bo1_Sphere_Aabb.aabbEnlargeFactor >= 1 + D0/(2 r_min) = " + str(needed)
						               + " (got " + str(bo1->aabbEnlargeFactor) + ")");
		}
	}
}

void CohPowderGuard::checkMotion() const
{
	const bool cellOk  = !scene->isPeriodic || (scene->cell->hSize.allFinite() && scene->cell->hSize.determinant() > 0);
	const Matrix3r velGrad = scene->isPeriodic ? scene->cell->velGrad : Matrix3r::Zero();
	Real       kinetic = 0;
	long       n       = 0;
	Body::id_t bad     = -1;
	if (cellOk)
		for (const auto& b : *scene->bodies) {
			if (!b || !dynamic_cast<const CohPowderMat*>(b->material.get())) continue;
			const State& s = *b->state;
			if (!s.pos.allFinite() || !s.vel.allFinite() || !s.angVel.allFinite()) {
				bad = b->getId();
				break;
			}
			const Vector3r v = s.vel - velGrad * s.pos;
			kinetic += 0.5 * (s.mass * v.squaredNorm() + s.inertia[2] * s.angVel[2] * s.angVel[2]);
			++n;
		}
	motionVerdict(cellOk, bad, kinetic, n);
}

void CohPowderGuard::motionVerdict(bool cellOk, Body::id_t nonFinite, Real kinetic, long n) const
{
	const std::string who = "CohPowderGuard";
	if (!cellOk) throw std::runtime_error(who + ": the periodic cell diverged or collapsed at iteration " + std::to_string(scene->iter));
	if (nonFinite >= 0)
		throw std::runtime_error(
		        who + ": body " + std::to_string(nonFinite) + " has a non-finite position or velocity at iteration " + std::to_string(scene->iter)
		        + " (the run diverged)");
	if (n > 0 && kinetic / n > maxKineticEnergy)
		throw std::runtime_error(
		        who + ": kinetic energy per grain " + str(kinetic / n) + " exceeds maxKineticEnergy = " + str(maxKineticEnergy) + " at iteration "
		        + std::to_string(scene->iter) + " (the run diverged)");
}

} // namespace yade
