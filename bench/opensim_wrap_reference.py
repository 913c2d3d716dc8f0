#!/usr/bin/env python3
"""OpenSim 4.6's wrapped muscle paths on arm26, as reference data for Borelli's wrap geometry.

    bench/opensim_wrap_reference.py [--fixtures DIR] [--output FILE]

Makes (once) a venv with `pip install opensim==4.6` (as bench/opensim_ik.py does) and re-runs itself
there. Loads `arm26/arm26.osim` from the fixtures (default ../shared/fixtures/opensim), sets a grid of
shoulder elevation and elbow flexion poses and, for every muscle whose path has a `PathWrap`, records:

- the ground positions of its path points, in order (arm26 has only fixed path points);
- its wraps in `PathWrapSet` order: the wrap object's name and `range` (1-based, as in the file);
- every wrap object's shape, quadrant and pose in ground (rotation matrix, surface frame in ground,
  row-major; origin, m), computed from its body's pose and its `xyz_body_rotation`/`translation`;
- OpenSim's path length (`GeometryPath::getLength`, m) and current path (`getCurrentPath`: the path
  points and wrap tangent points in ground, each wrap point named by its wrap object).

The same is recorded for two variants of arm26 made in memory, since arm26 has no sphere or
torus: `sphere_variant` (TRIlat and TRImed over a WrapSphere, unrestricted and +x only, in place of
the TRI cylinder) and `torus_variant` (TRIlat threading a WrapTorus).

Writes JSON (default crates/borelli-core/tests/data/arm26_wrap_reference.json), read by
crates/borelli-core/tests/wrap_opensim.rs. The model is OpenSim arm26 (Holzbaur et al. 2005),
CC BY 3.0; the file says so.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
VENV = Path(
    os.environ.get("BORELLI_OPENSIM_VENV", Path(tempfile.gettempdir()) / "borelli-opensim-venv")
)
SHOULDER = [-0.5, 0.0, 0.5, 1.0, 1.5]
ELBOW = [0.0, 0.4, 0.8, 1.2, 1.6, 2.0, 2.26]
# Body-fixed XYZ rotation (rad) and translation (m) of the torus in r_humerus: Z along TRIlat's
# segment from its 4th to its 5th point at 1 rad of elbow flexion, the segment 15 mm off the axis.
TORUS_ROTATION = [1.5767037492204103, 0.08009483766728365, 3.1411199998193218]
TORUS_TRANSLATION = [-0.03152550986113156, -0.2794394273171415, -0.012143028606766686]


def ensure_venv():
    """Re-runs this script inside a venv that has OpenSim, making the venv the first time."""
    if os.environ.get("BORELLI_IN_OPENSIM_VENV") == "1":
        return
    python = VENV / "bin" / "python"
    if not python.exists():
        print(f"making a venv with OpenSim 4.6 in {VENV} ...", file=sys.stderr)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run([str(python), "-m", "pip", "install", "-q", "opensim==4.6"], check=True)
    env = dict(os.environ, BORELLI_IN_OPENSIM_VENV="1")
    os.execve(str(python), [str(python), __file__, *sys.argv[1:]], env)


def vec(v):
    return [v.get(0), v.get(1), v.get(2)]


def body_fixed_xyz(a, b, c):
    """Rotation matrix of a body-fixed X-Y-Z sequence, R = Rx(a) Ry(b) Rz(c)."""
    def mul(p, q):
        return [[sum(p[i][k] * q[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    ca, sa, cb, sb, cc, sc = math.cos(a), math.sin(a), math.cos(b), math.sin(b), math.cos(c), math.sin(c)
    rx = [[1, 0, 0], [0, ca, -sa], [0, sa, ca]]
    ry = [[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]]
    rz = [[cc, -sc, 0], [sc, cc, 0], [0, 0, 1]]
    return mul(mul(rx, ry), rz)


def wrap_pose_in_ground(osim, state, wo):
    """Rotation (row-major) and origin of the wrap surface frame in ground."""
    frame = wo.getFrame()
    origin = vec(frame.findStationLocationInGround(state, osim.Vec3(0, 0, 0)))
    columns = []
    for axis in range(3):
        e = [0.0, 0.0, 0.0]
        e[axis] = 1.0
        tip = vec(frame.findStationLocationInGround(state, osim.Vec3(*e)))
        columns.append([tip[i] - origin[i] for i in range(3)])
    body = [[columns[j][i] for j in range(3)] for i in range(3)]
    local = body_fixed_xyz(*vec(wo.get_xyz_body_rotation()))
    rotation = [[sum(body[i][k] * local[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    t = vec(wo.get_translation())
    translation = [origin[i] + sum(body[i][k] * t[k] for k in range(3)) for i in range(3)]
    return {"rotation": rotation, "translation": translation}


def shape_of(osim, wo):
    kind = wo.getConcreteClassName()
    out = {"quadrant": wo.get_quadrant()}
    if kind == "WrapCylinder":
        c = osim.WrapCylinder.safeDownCast(wo)
        out.update(shape="cylinder", radius=c.get_radius(), length=c.get_length())
    elif kind == "WrapEllipsoid":
        e = osim.WrapEllipsoid.safeDownCast(wo)
        out.update(shape="ellipsoid", semi_axes=vec(e.get_dimensions()))
    elif kind == "WrapTorus":
        t = osim.WrapTorus.safeDownCast(wo)
        out.update(shape="torus", inner_radius=t.get_inner_radius(),
                   outer_radius=t.get_outer_radius())
    elif kind == "WrapSphere":
        out.update(shape="sphere", radius=osim.WrapSphere.safeDownCast(wo).get_radius())
    else:
        raise SystemExit(f"wrap object {wo.getName()}: {kind} is not recorded")
    return out


def record(osim, model, only=None):
    """Wrap objects, wrapped muscles and, per pose, inputs and OpenSim's paths (see the docstring)."""
    state = model.initSystem()
    muscles, objects = {}, {}
    for i in range(model.getMuscles().getSize()):
        muscle = model.getMuscles().get(i)
        wraps = muscle.getGeometryPath().getWrapSet()
        if wraps.getSize() == 0 or (only is not None and muscle.getName() not in only):
            continue
        entries = []
        for k in range(wraps.getSize()):
            pw = wraps.get(k)
            wo = pw.getWrapObject()
            objects[wo.getName()] = shape_of(osim, wo)
            entries.append({"object": wo.getName(), "method": pw.getMethod(),
                            "range": [pw.getStartPoint(), pw.getEndPoint()]})
        muscles[muscle.getName()] = entries

    poses = []
    for shoulder in SHOULDER:
        for elbow in ELBOW:
            model.getCoordinateSet().get("r_shoulder_elev").setValue(state, shoulder, False)
            model.getCoordinateSet().get("r_elbow_flex").setValue(state, elbow, False)
            model.realizePosition(state)
            pose = {"r_shoulder_elev": shoulder, "r_elbow_flex": elbow,
                    "wrap_poses": {}, "muscles": {}}
            for name in objects:
                wo = None
                for b in range(model.getBodySet().getSize()):
                    set_ = model.getBodySet().get(b).getWrapObjectSet()
                    if set_.contains(name):
                        wo = set_.get(name)
                pose["wrap_poses"][name] = wrap_pose_in_ground(osim, state, wo)
            for name in muscles:
                gp = model.getMuscles().get(name).getGeometryPath()
                points = gp.getPathPointSet()
                fixed = [vec(points.get(j).getLocationInGround(state)) for j in range(points.getSize())]
                current = gp.getCurrentPath(state)
                path = []
                for j in range(current.getSize()):
                    p = current.get(j)
                    wrap_point = osim.PathWrapPoint.safeDownCast(p)
                    if wrap_point is not None:
                        path.append({"wrap": wrap_point.getWrapObject().getName(),
                                     "position": vec(p.getLocationInGround(state))})
                    else:
                        path.append({"point": [points.get(k).getName() for k in
                                               range(points.getSize())].index(p.getName())})
                pose["muscles"][name] = {"points": fixed, "length": gp.getLength(state),
                                         "path": path}
            poses.append(pose)
    return {"wrap_objects": objects, "muscles": muscles, "poses": poses}


def variant(osim, fixtures, wraps):
    """arm26 with each (muscle, wrap object) pair's muscle wrapping over that object alone, the
    object fixed on r_humerus; recorded for those muscles."""
    model = osim.Model(str(fixtures / "arm26" / "arm26.osim"))
    humerus = model.getBodySet().get("r_humerus")
    for muscle, wrap in wraps:
        humerus.addWrapObject(wrap)
        path = model.getMuscles().get(muscle).updGeometryPath()
        path.updWrapSet().clearAndDestroy()
        path.addPathWrap(wrap)
    model.finalizeConnections()
    return record(osim, model, [m for m, _ in wraps])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fixtures", default=REPO.parent.parent / "shared" / "fixtures" / "opensim",
                        type=Path)
    parser.add_argument("--output", type=Path,
                        default=REPO / "crates/borelli-core/tests/data/arm26_wrap_reference.json")
    args = parser.parse_args()
    if not (args.fixtures / "arm26" / "arm26.osim").exists():
        args.fixtures = Path("/work/shared/fixtures/opensim")
    ensure_venv()
    import opensim as osim

    osim.Logger.setLevelString("error")
    model = osim.Model(str(args.fixtures / "arm26" / "arm26.osim"))
    arm26 = record(osim, model)

    # The same arm with TRIlat and TRImed wrapping over spheres in place of the TRI cylinder
    # (arm26 itself has none): one unrestricted, one restricted to the surface's +x side.
    def sphere(name, quadrant):
        sphere = osim.WrapSphere()
        sphere.setName(name)
        sphere.set_radius(0.018)
        sphere.set_translation(osim.Vec3(0.0028, -0.2919, -0.0069))
        sphere.set_quadrant(quadrant)
        return sphere

    spheres = variant(osim, args.fixtures, [("TRIlat", sphere("TRIsphere", "all")),
                                            ("TRImed", sphere("TRIsphere_x", "x"))])

    # And with TRIlat threading a torus (tube 8 mm, centre circle 20 mm) on r_humerus whose axis
    # runs along its last segment at 1 rad of elbow flexion, 15 mm off that segment.
    torus = osim.WrapTorus()
    torus.setName("TRItorus")
    torus.set_inner_radius(0.008)
    torus.set_outer_radius(0.02)
    torus.set_xyz_body_rotation(osim.Vec3(*TORUS_ROTATION))
    torus.set_translation(osim.Vec3(*TORUS_TRANSLATION))
    tori = variant(osim, args.fixtures, [("TRIlat", torus)])

    out = {
        "source": "OpenSim arm26 (Holzbaur et al. 2005), CC BY 3.0; paths computed by OpenSim "
                  + osim.__version__ + " with bench/opensim_wrap_reference.py",
        "units": "m; rotations are row-major matrices of the wrap surface frame in ground",
        **arm26,
        "sphere_variant": {
            "description": "arm26 with TRIlat and TRImed wrapping over an 18 mm WrapSphere on "
                           "r_humerus at the TRI cylinder's origin instead of TRI",
            **spheres,
        },
        "torus_variant": {
            "description": "arm26 with TRIlat threading a WrapTorus (inner_radius 8 mm, "
                           "outer_radius 20 mm) on r_humerus instead of wrapping over TRI",
            **tori,
        },
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(out, separators=(",", ":")) + "\n")
    print(f"wrote {args.output} ({len(arm26['poses'])} poses)", file=sys.stderr)


if __name__ == "__main__":
    main()
