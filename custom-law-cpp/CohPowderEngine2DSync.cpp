// CohPowderEngine2D and YADE's containers: reading the scene into the engine's arrays (pull), building
// the Verlet list, and writing the arrays back into bodies, forces and interactions (publish).
#include "CohPowder.hpp"
#include "CohPowderEngine2D.hpp"
#include "PeriStressController2D.hpp"
#include <core/Scene.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/dem/ScGeom.hpp>
#include <algorithm>
#include <map>
#include <tuple>

namespace yade {

namespace {
	const std::string who = "CohPowderEngine2D: ";
	[[noreturn]] void refuse(const std::string& what) { throw std::runtime_error(who + what); }
	std::string       body(Body::id_t id) { return "body " + std::to_string(id); }
	//! the order of the list: (i, j), then the image
	bool before(const CohPowderEngine2D::Pair& a, const CohPowderEngine2D::Pair& b)
	{
		return std::tie(a.i, a.j, a.cx, a.cy) < std::tie(b.i, b.j, b.cx, b.cy);
	}
}

// ---------------------------------------------------------------- pull

void CohPowderEngine2D::pull()
{
	pulls++;
	ready = false;
	toErase.clear(); // YADE's container is what holds the interactions now
	pullEngines();
	pullBodies();
	std::vector<Carried> fromYade = pullInteractions();
	rangeMax                      = 0;
	rollingOn                     = false;
	for (const auto& c : params) {
		rangeMax  = math::max(rangeMax, c.range());
		rollingOn = rollingOn || c.kr > 0;
	}
	viscousOn = std::any_of(materials.begin(), materials.end(), [](const cohpowder::MaterialValues& m) { return m.zetaT > 0 || m.zetaR > 0; })
	        || std::any_of(fromYade.begin(), fromYade.end(), [](const Carried& c) { return c.ct != 0 || c.cr != 0; });
	Real rMax = 0;
	for (const auto& d : disks.hot)
		rMax = math::max(rMax, d.r);
	rCut = 2 * rMax + rangeMax;
	if (guard) guard->checkScene();
	rebuild(std::move(fromYade), true);
	ready = true;
	readCell(); // the cell's size against the list's cut-off
}

void CohPowderEngine2D::pullEngines()
{
	guard      = nullptr;
	controller = nullptr;
	for (const auto& e : scene->engines) {
		if (e.get() == this || e->dead) continue;
		auto* g = dynamic_cast<CohPowderGuard*>(e.get());
		auto* c = dynamic_cast<PeriStressController2D*>(e.get());
		if (g && !guard) guard = g;
		else if (c && !controller)
			controller = c;
		else
			refuse("the engine list holds a live " + e->getClassName() + (e->label.empty() ? "" : " ('" + e->label + "')")
			       + ", which cannot run beside this engine (only one CohPowderGuard and one PeriStressController2D can): it does the work of "
			         "ForceResetter, the collider, the interaction loop and the integrator, and writes YADE's containers only when Python has the scene");
	}
	if (guard) guard->scene = scene; // the engine runs them before YADE's loop reaches them
	if (controller) controller->scene = scene;
}

void CohPowderEngine2D::pullBodies()
{
	auto&                             bodies = *scene->bodies;
	std::map<const Material*, uint16_t> index;
	materials.clear();
	long n = 0;
	for (const auto& b : bodies)
		n += bool(b);
	disks.resize(n);
	const unsigned planar = State::DOF_Z | State::DOF_RX | State::DOF_RY;
	long           k      = 0;
	for (const auto& b : bodies) {
		if (!b) continue;
		const Body::id_t id = b->getId();
		if (b->isClump() || b->isClumpMember()) refuse(body(id) + " is a clump or a member of one, which this engine does not take");
		const auto* sphere = dynamic_cast<const Sphere*>(b->shape.get());
		if (!sphere) refuse(body(id) + " has the shape " + (b->shape ? b->shape->getClassName() : "None") + ", not a Sphere (a disk)");
		const auto* mat = dynamic_cast<const CohPowderMat*>(b->material.get());
		if (!mat) refuse(body(id) + " has the material " + (b->material ? b->material->getClassName() : "None") + ", not a CohPowderMat");
		const State& s = *b->state;
		if ((s.blockedDOFs & planar) != planar) refuse(body(id) + " is not constrained to the xy plane: its blockedDOFs must include 'zXY'");
		if (s.vel[2] != 0 || s.angVel[0] != 0 || s.angVel[1] != 0)
			refuse(body(id) + " moves out of the plane (its velocity along z or its spin about x or y is not zero)");
		if (!index.count(mat)) {
			index[mat] = uint16_t(materials.size());
			materials.push_back(mat->values());
		}
		disks.hot[k] = Disks::Hot { s.pos[0], s.pos[1], s.vel[0], s.vel[1], s.angVel[2], sphere->radius, 1 / s.mass, 1 / s.inertia[2] };
		disks.id[k] = id, disks.z[k] = s.pos[2], disks.mass[k] = s.mass, disks.inertia[k] = s.inertia[2];
		disks.material[k] = index[mat];
		disks.dofs[k]     = uint8_t(((s.blockedDOFs & State::DOF_X) ? BLOCK_X : 0) | ((s.blockedDOFs & State::DOF_Y) ? BLOCK_Y : 0)
                                        | ((s.blockedDOFs & State::DOF_RZ) ? BLOCK_RZ : 0) | (s.blockedDOFs == State::DOF_ALL ? BLOCK_ALL : 0)
                                        | (s.isDamped ? DAMPED : 0));
		k++;
	}
	params.clear();
	const long nm = long(materials.size());
	materialPair.assign(nm * nm, 0);
	for (long a = 0; a < nm; a++)
		for (long c = 0; c < nm; c++)
			materialPair[a * nm + c] = paramIndex(cohpowder::pairConstants(materials[a], materials[c], 1, 1, 1, 1));
}

uint16_t CohPowderEngine2D::paramIndex(const cohpowder::PairConstants& c)
{
	auto same = [&](const cohpowder::PairConstants& p) {
		return p.kn == c.kn && p.kt == c.kt && p.mu == c.mu && p.f0 == c.f0 && p.d0 == c.d0 && p.kr == c.kr && p.muR == c.muR;
	};
	const auto it = std::find_if(params.begin(), params.end(), same);
	if (it != params.end()) return uint16_t(it - params.begin());
	if (params.size() >= 65535) refuse("more than 65535 different sets of contact constants");
	params.push_back(c);
	params.back().cn = params.back().ct = params.back().cr = 0; // per pair
	return uint16_t(params.size() - 1);
}

std::vector<CohPowderEngine2D::Carried> CohPowderEngine2D::pullInteractions()
{
	std::vector<int> row(scene->bodies->size(), -1);
	for (long k = 0; k < disks.size(); k++)
		row[disks.id[k]] = int(k);
	std::vector<Carried>                 out;
	std::vector<shared_ptr<Interaction>> erase; // potential interactions of a collider, and real ones in the other order
	for (const auto& I : *scene->interactions) {
		if (!I->isReal()) {
			erase.push_back(I);
			continue;
		}
		const auto* geom = dynamic_cast<const ScGeom*>(I->geom.get());
		const auto* phys = dynamic_cast<const CohPowderPhys*>(I->phys.get());
		const std::string pair = "the interaction of bodies " + std::to_string(I->getId1()) + " and " + std::to_string(I->getId2());
		if (!geom) refuse(pair + " has the geometry " + I->geom->getClassName() + ", not a ScGeom");
		if (!phys) refuse(pair + " has the physics " + I->phys->getClassName() + ", not a CohPowderPhys");
		const bool swap = I->getId1() > I->getId2();
		Carried    c;
		Pair&      p = c.pair;
		p.i = row[swap ? I->getId2() : I->getId1()], p.j = row[swap ? I->getId1() : I->getId2()];
		p.cx = swap ? -I->cellDist[0] : I->cellDist[0], p.cy = swap ? -I->cellDist[1] : I->cellDist[1];
		if (I->cellDist[2] != 0) refuse(pair + " crosses the cell along z");
		p.flags   = ACTIVE | (phys->isContact ? CONTACT : 0);
		p.ft      = phys->ft; // the same number along t after a swap of the two disks; Gamma_R on disk 2 changes sign
		p.gapRate = phys->gapRate;
		p.cn      = phys->cn;
		p.param   = paramIndex(phys->constants());
		c.rolling = swap ? -phys->rollingMoment : phys->rollingMoment;
		c.ct = phys->ct, c.cr = phys->cr, c.born = I->iterMadeReal;
		if (swap) erase.push_back(I); // written anew, in (i, j) order, at the next publish
		else
			c.yade = I;
		out.push_back(std::move(c));
	}
	for (const auto& I : erase)
		unpublish(I);
	std::sort(out.begin(), out.end(), [](const Carried& a, const Carried& b) { return before(a.pair, b.pair); });
	return out;
}

// ---------------------------------------------------------------- the list

void CohPowderEngine2D::rebuild(std::vector<Carried> carried, bool pulled)
{
	rebuilds++;
	needRebuild = false;
	if (!pulled) { // the current list's interacting pairs, in its order; the published interactions of the others go
		carried.clear();
		for (long k = 0; k < long(pairs.size()); k++)
			if (pairs[k].flags & ACTIVE) carried.push_back(Carried { pairs[k], rolling[k], ct[k], cr[k], born[k], yade[k] });
			else if (yade[k])
				toErase.push_back(yade[k]);
	}
	const long        n = disks.size();
	std::vector<Real> x(n), y(n), r(n);
	for (long k = 0; k < n; k++)
		x[k] = disks.hot[k].x, y[k] = disks.hot[k].y, r[k] = disks.hot[k].r;
	std::vector<planar::Candidate> found;
	if (!planar::neighbourPairs(x.data(), y.data(), r.data(), n, cellNow, rangeMax + skin, found))
		refuse("the periodic cell (" + std::to_string(cellNow.minHeight()) + " across) is narrower than twice the cut-off "
		       + std::to_string(rCut + skin) + " of the Verlet list (2 max r + the law's range + skin): too small a cell for this engine");
	std::vector<Carried> merged;
	merged.reserve(found.size() + 16);
	size_t a = 0, b = 0;
	while (a < found.size() || b < carried.size()) {
		Pair fresh;
		if (a < found.size()) fresh.i = found[a].i, fresh.j = found[a].j, fresh.cx = found[a].cx, fresh.cy = found[a].cy;
		if (b < carried.size() && (a == found.size() || !before(fresh, carried[b].pair))) {
			const bool same = a < found.size() && !before(carried[b].pair, fresh);
			merged.push_back(std::move(carried[b++])); // an interacting pair keeps its memory (one out of reach is dropped by the law)
			a += same;
		} else {
			merged.push_back(Carried { fresh, 0, 0, 0, -1, nullptr });
			a++;
		}
	}
	const long M = long(merged.size());
	pairs.resize(M), rolling.resize(M), ct.resize(M), cr.resize(M), born.resize(M), yade.resize(M);
	for (long k = 0; k < M; k++) {
		pairs[k] = merged[k].pair, rolling[k] = merged[k].rolling, ct[k] = merged[k].ct, cr[k] = merged[k].cr, born[k] = merged[k].born;
		yade[k] = std::move(merged[k].yade);
	}
	disks.x0 = x;
	disks.y0 = y;
	cell0    = cellNow;
	maxMove  = 0;
	listPairs = M;
	setThreadRanges();
}

// ---------------------------------------------------------------- publish

void CohPowderEngine2D::unpublish(const shared_ptr<Interaction>& I) { scene->interactions->erase(I->getId1(), I->getId2(), I->linIx); }

CohPowderEngine2D::Record CohPowderEngine2D::staticRecord(long k) const
{
	const Pair&          p = pairs[k];
	const planar::Cell2& h = cellNow;
	const Disks::Hot &   a = disks.hot[p.i], &b = disks.hot[p.j];
	const Real           dx = b.x + (h.h00 * p.cx + h.h01 * p.cy) - a.x, dy = b.y + (h.h10 * p.cx + h.h11 * p.cy) - a.y;
	const Real           d = sqrt(dx * dx + dy * dy), gap = d - (a.r + b.r);
	const auto&          c  = params[p.param];
	const auto           fN = cohpowder::normalForce(gap, 0, c.kn, c.f0, c.d0, 0);
	Record               rec;
	rec.h = gap, rec.nx = dx / d, rec.ny = dy / d;
	rec.cpx = a.x + (a.r + gap / 2) * rec.nx, rec.cpy = a.y + (a.r + gap / 2) * rec.ny;
	rec.fnElastic = fN.elastic, rec.fnAdhesive = fN.adhesive;
	return rec;
}

void CohPowderEngine2D::publish(bool withRecord)
{
	auto& bodies = *scene->bodies;
	for (long k = 0; k < disks.size(); k++) {
		State& s = *bodies[disks.id[k]]->state;
		const Disks::Hot& d = disks.hot[k];
		s.pos               = Vector3r(d.x, d.y, disks.z[k]);
		s.vel               = Vector3r(d.vx, d.vy, 0);
		s.angVel            = Vector3r(0, 0, d.w);
	}
	scene->forces.reset(scene->iter);
	for (long k = 0; k < disks.size(); k++) {
		scene->forces.addForce(disks.id[k], Vector3r(disks.load[k].fx, disks.load[k].fy, 0));
		scene->forces.addTorque(disks.id[k], Vector3r(0, 0, disks.load[k].tz));
	}
	scene->forces.sync();
	for (const auto& I : toErase)
		unpublish(I);
	toErase.clear();
	long active = 0;
	for (long k = 0; k < long(pairs.size()); k++) {
		if (pairs[k].flags & ACTIVE) {
			publishInteraction(k, withRecord ? records[k] : staticRecord(k));
			active++;
		} else if (yade[k]) {
			unpublish(yade[k]);
			yade[k].reset();
		}
	}
	activePairs = active;
	published   = true;
}

void CohPowderEngine2D::publishInteraction(long k, const Record& rec)
{
	const Pair&              p = pairs[k];
	shared_ptr<Interaction>& I = yade[k];
	if (!I) {
		I               = shared_ptr<Interaction>(new Interaction(disks.id[p.i], disks.id[p.j]));
		I->cellDist     = Vector3i(p.cx, p.cy, 0);
		I->geom         = shared_ptr<ScGeom>(new ScGeom);
		I->phys         = shared_ptr<CohPowderPhys>(new CohPowderPhys);
		I->iterMadeReal = born[k];
		scene->interactions->insert(I);
	}
	const Vector3r n(rec.nx, rec.ny, 0), t(-rec.ny, rec.nx, 0);
	auto&          g    = static_cast<ScGeom&>(*I->geom);
	g.penetrationDepth  = -rec.h;
	g.normal            = n;
	g.contactPoint      = Vector3r(rec.cpx, rec.cpy, disks.z[p.i]);
	g.radius1           = disks.hot[p.i].r;
	g.radius2           = disks.hot[p.j].r;
	g.shearInc          = rec.dut * t;
	auto&                    phys = static_cast<CohPowderPhys&>(*I->phys);
	cohpowder::PairConstants c    = params[p.param];
	c.cn = p.cn, c.ct = ct[k], c.cr = cr[k];
	phys.setConstants(c);
	cohpowder::PairLoad out;
	out.fN             = cohpowder::NormalForce { rec.fnElastic, rec.fnAdhesive, rec.fnViscous };
	out.tang           = cohpowder::SpringSlider { p.ft, rec.sliding };
	out.roll           = cohpowder::SpringSlider { rolling[k], rec.rolling };
	out.ftViscous      = rec.ftViscous;
	out.rollingViscous = rec.rollingViscous;
	phys.setState(rec.h, cohpowder::PairMemory { p.ft, rolling[k], p.gapRate, bool(p.flags & CONTACT) }, out);
	phys.normalForce = phys.fn * n;
	phys.shearForce  = out.tangentialTotal() * t;
}

void CohPowderEngine2D::preSave(CohPowderEngine2D&)
{
	if (ready && !published && scene) publish(false);
}

} // namespace yade
