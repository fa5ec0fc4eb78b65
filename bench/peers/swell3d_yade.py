# The 3D oedometer cell of bench/peers/swell3d.lmp in YADE (Debian's yade), for a second peer:
# spheres in a vertical cylinder with a flat base and a loaded top plate, then swelling (eq. 1, x
# from eq. 3) over the timed steps.
#   yade -j1 -n -x bench/peers/swell3d_yade.py [key=value ...]
# keys (defaults): n=1000 grains poured, seed=1, diameter=0.016 (m, the cylinder), force=0.5 (N),
#   k0=4.29e8 (N/m^2), steps=2000 timed swelling steps, settle=2000, pour=20000 untimed steps,
#   dt (s, default as swell3d.lmp: swelldem's criterion at the start of swelling),
#   damping=0.3 (Cundall's local damping of NewtonIntegrator, swelldem's default; 0 = none, as LAMMPS),
#   grow_every=10 (steps between two radius updates), data=FILE (the grains of a LAMMPS data file,
#   atom_style sphere: id type diameter density x y z; type 1 grains; other types, such as the
#   LAMMPS plate's spheres, are left out: the plate is placed just above the highest grain).
# The same physics as swell3d.lmp where YADE has it: Hertz-Mindlin (Ip2_FrictMat_FrictMat_MindlinPhys
# + Law2_ScGeom_MindlinPhys_Mindlin), F_n = (4/3) E* sqrt(R*) delta^(3/2) with E* = k0, so each
# material's Young modulus is E = 2 (1 - nu^2) k0 (walls included: a wall contact then also has
# E* = k0, swelldem's wall stiffness k0), nu = 0.3, which makes Mindlin's k_t/k_n = 2(1-nu)/(2-nu),
# friction 0.8 (frictionAngle atan 0.8), normal damping from the restitution 0.5 (YADE's en), gravity
# 9.81 m/s^2 along -z, radii grown by eq. 1 with x from eq. 3 (utils.growParticles, mass and inertia
# updated, constant density). The cylinder: geom.facetCylinder of 72 facets whose inscribed radius is
# the cylinder's; the base: a wall z = 0. The plate: a rigid wall (flat, unlike LAMMPS's layer of
# spheres) moving along z only under the constant force F (O.forces.setPermF), its mass that of the
# LAMMPS plate layer (316 spheres of d_max at 16 mm). Not in YADE: the softening of eq. 2, the
# adaptive time step.
import math
import sys
import time

from yade import geom, utils
from yade.wrapper import *  # noqa: F401,F403 (the engines and materials)
from yade.minieigenHP import Vector3

cfg = dict(n=1000, seed=1, diameter=0.016, force=0.5, k0=4.29e8, steps=2000, settle=2000, pour=20000,
            damping=0.3, grow_every=10, dt=0.0, data="")
for arg in sys.argv[1:]:
    key, _, value = arg.partition("=")
    if key not in cfg:
        sys.exit(f"swell3d_yade.py: unknown key {key!r} (keys: {', '.join(cfg)})")
    cfg[key] = type(cfg[key])(value) if not isinstance(cfg[key], str) else value

D_MIN, D_MAX, RHO, NU, MU, E_REST = 0.000625, 0.0008, 1300.0, 0.3, 0.8, 0.5
R = 0.5 * cfg["diameter"]
k0, force = cfg["k0"], cfg["force"]


def swelldem_dt():
    """swelldem's dt = 0.3 sqrt(m_min / k_n) at the start of swelling, as swell3d.lmp estimates it."""
    dmean = 0.5 * (D_MIN + D_MAX)
    fc = force / (math.pi * R * R / dmean**2)
    rstar = 0.25 * dmean
    delta = (fc / (4.0 / 3.0 * k0 * math.sqrt(rstar))) ** (2.0 / 3.0)
    mmin = RHO * math.pi / 6.0 * D_MIN**3
    return 0.3 * math.sqrt(mmin / (2.0 * k0 * math.sqrt(rstar * delta)))


def lammps_atoms(path):
    """(type, diameter, density, x, y, z) of every atom in a LAMMPS data file's Atoms section."""
    rows, inside = [], False
    with open(path) as f:
        for line in f:
            words = line.split("#")[0].split()
            if line.startswith("Atoms"):
                inside = True
                continue
            if inside and words and not words[0].lstrip("-").replace(".", "").isdigit():
                break
            if inside and len(words) >= 7:
                rows.append((int(words[1]), *map(float, words[2:7])))
    return rows


def lattice_cloud(n, seed):
    """The first n sites of a simple cubic lattice of pitch 1.05 d_max inside the cylinder (less
    d_max), from the base up, diameters uniform in [d_min, d_max] (swell3d.lmp's cloud)."""
    import random
    rnd = random.Random(seed)
    a = 1.05 * D_MAX
    m = int(R / a) + 1
    layer = [((i + 0.5) * a, (j + 0.5) * a) for j in range(-m, m) for i in range(-m, m)
             if math.hypot((i + 0.5) * a, (j + 0.5) * a) <= R - D_MAX]
    out = []
    for k in range(n // len(layer) + 1):
        out += [(1, rnd.uniform(D_MIN, D_MAX), RHO, x, y, (k + 0.5) * a) for (x, y) in layer]
    return out[:n]


def plate_mass():
    """The mass of swell3d.lmp's plate: spheres of d_max on a square grid of pitch d_max within R."""
    m = int(R / D_MAX) + 1
    count = sum(1 for i in range(-m, m) for j in range(-m, m) if math.hypot((i + 0.5) * D_MAX, (j + 0.5) * D_MAX) <= R)
    return count * RHO * math.pi / 6.0 * D_MAX**3


E = 2.0 * (1.0 - NU * NU) * k0
grain_mat = O.materials.append(FrictMat(young=E, poisson=NU, density=RHO, frictionAngle=math.atan(MU)))
wall_mat = O.materials.append(FrictMat(young=E, poisson=NU, density=RHO, frictionAngle=math.atan(MU)))

atoms = lammps_atoms(cfg["data"]) if cfg["data"] else lattice_cloud(cfg["n"], cfg["seed"])
grains = []
for (t, d, rho, x, y, z) in atoms:
    if t != 1:
        continue
    b = utils.sphere((x, y, z), 0.5 * d, material=grain_mat)
    if rho != RHO:  # a data file's own density
        b.state.mass = rho * math.pi / 6.0 * d**3
        b.state.inertia = Vector3(1, 1, 1) * 0.1 * b.state.mass * d * d
    grains.append(O.bodies.append(b))
top = max(O.bodies[g].state.pos[2] + O.bodies[g].shape.radius for g in grains)
height = 3.0 * top + 10 * D_MAX
segments = 72
side = geom.facetCylinder((0, 0, 0.5 * height), R / math.cos(math.pi / segments), height,
                          segmentsNumber=segments, wallMask=4, material=wall_mat)
O.bodies.append(side)
O.bodies.append(utils.wall(0.0, axis=2, sense=1, material=wall_mat))

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Facet_Aabb(), Bo1_Wall_Aabb()], verletDist=1.2e-4),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Facet_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_MindlinPhys(en=E_REST, es=E_REST)],
                    [Law2_ScGeom_MindlinPhys_Mindlin()]),
    NewtonIntegrator(gravity=(0, 0, -9.81), damping=cfg["damping"], label="newton"),
]
O.dt = cfg["dt"] if cfg["dt"] > 0 else swelldem_dt()


def highest():
    return max(O.bodies[g].state.pos[2] + O.bodies[g].shape.radius for g in grains)


if not cfg["data"]:  # pouring (untimed): 16 g, then 1 g, as swell3d.lmp
    newton.gravity = (0, 0, -16 * 9.81)
    O.run(cfg["pour"], True)
    newton.gravity = (0, 0, -9.81)
    O.run(cfg["pour"] // 4, True)
    print(f"poured: {len(grains)} grains, top of the packing at {highest():.9g} m")

# The flat plate just above the highest grain (grains of a LAMMPS packing reach between its plate's spheres).
plate = O.bodies[O.bodies.append(utils.wall(highest() + 0.05 * D_MAX, axis=2, sense=-1, material=wall_mat))]
plate.state.blockedDOFs = "xyXYZ"
plate.state.mass = plate_mass()
plate.state.inertia = Vector3(1, 1, 1)  # rotations blocked: any non-zero value
plate.dynamic = True
O.forces.setPermF(plate.id, Vector3(0, 0, -force))
print(f"plate: mass {plate.state.mass:.6g} kg, F = {force} N, dt = {O.dt:.9g} s")
O.run(cfg["settle"], True)
z0 = plate.state.pos[2]
print(f"plate after the settle: {z0:.9g} m")

# Timed: swelling. x = 0.5 (1 - exp(-k / tau)) over the run (eq. 3), r = r0 (1 + x)^(1/3) (eq. 1).
steps, every = cfg["steps"], cfg["grow_every"]
tau = steps / math.log(100.0)
start = O.iter


def scale(k):
    return (1.0 + 0.5 * (1.0 - math.exp(-k / tau))) ** (1.0 / 3.0)


last = [1.0]  # the scale of the last update


def grow():
    s = scale(O.iter - start)
    utils.growParticles(s / last[0], updateMass=True, dynamicOnly=True)
    last[0] = s


O.engines = O.engines + [PyRunner(command="grow()", iterPeriod=every, initRun=False)]
cpu0, wall0 = time.process_time(), time.time()
O.run(steps, True)
cpu, wall = time.process_time() - cpu0, time.time() - wall0
print(f"timed: {len(grains)} grains, {steps} steps, cpu {cpu:.3f} s, wall {wall:.3f} s, "
      f"cpu us/grain-step {1e6 * cpu / steps / len(grains):.4f}; plate after swelling: {plate.state.pos[2]:.9g} m "
      f"(dh/h0 from the settled plate: {(plate.state.pos[2] - z0) / z0:.5g})")
