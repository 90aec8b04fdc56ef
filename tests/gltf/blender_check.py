# Blender reads back a guidesim glTF export and compares it with the telemetry CSV
# (docs/export.md, "What the tests check"):
#
#   blender -b --factory-startup --python tests/gltf/blender_check.py -- \
#       shot.glb telemetry.csv [--fps 30 --frame-count 241] [--frames 7]
#
# 1. Reads the file's asset.extras.guidesim (fps, frame_count, first_frame), sets Blender's
#    scene fps from it BEFORE the import (the importer places a key at time t on frame
#    t x scene fps), checks them against --fps and --frame-count when given.
# 2. Imports it (bpy.ops.import_scene.gltf) and checks the animation's frame range (the keys
#    of every body object span first_frame .. first_frame + frame_count - 1).
# 3. At up to --frames frames whose time is a whole number of timesteps (so they fall on
#    telemetry rows; the timestep is read from the CSV's times), reads every body object's
#    world matrix and compares it, turned back from Blender's Z-up to glTF's Y-up, with the
#    CSV row of that body at that time: position to 1e-4 m, rotation to 0.01 degrees. A body
#    with no row at that time (not spawned yet) must have scale 0.
# Prints the worst errors found; exits 0 when every check passes, 1 otherwise (and 2 on a
# usage error), so that CTest fails. Blender's own exit status is 0 even when a script
# raises, so the script ends with os._exit(status).
import csv
import json
import math
import os
import struct
import sys
import time
import traceback

POSITION_TOLERANCE = 1e-4   # m
ANGLE_TOLERANCE = 0.01      # degrees


def fail_usage(message):
    print("blender_check.py: error: " + message, flush=True)
    os._exit(2)


def read_gltf_json(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] == b"glTF":
        length, kind = struct.unpack("<II", data[12:20])
        if kind != 0x4E4F534A:
            raise ValueError("the first chunk of '%s' is not JSON" % path)
        return json.loads(data[20:20 + length].decode("utf-8"))
    return json.loads(data.decode("utf-8"))


def angle_between(a, b):
    # The angle (degrees) of the rotation between unit quaternions a and b (w, x, y, z), from
    # conj(a) * b by atan2: acos of their dot product loses all precision near 0 (a float
    # error of 6e-8 in the dot is 0.04 degrees there).
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    w = aw * bw + ax * bx + ay * by + az * bz
    x = aw * bx - ax * bw - ay * bz + az * by
    y = aw * by + ax * bz - ay * bw - az * bx
    z = aw * bz - ax * by + ay * bx - az * bw
    return math.degrees(2 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w)))


def read_telemetry(path):
    # {(time string key, body): (position, quaternion w x y z)}, the sorted distinct times.
    rows = {}
    times = set()
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            t = float(r["time"])
            times.add(t)
            rows[(round(t, 9), r["body"])] = (
                (float(r["px"]), float(r["py"]), float(r["pz"])),
                (float(r["qw"]), float(r["qx"]), float(r["qy"]), float(r["qz"])))
    return rows, sorted(times)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) < 2:
        fail_usage("usage: blender -b --factory-startup --python blender_check.py -- "
                   "SHOT.glb TELEMETRY.csv [--fps N] [--frame-count N] [--frames N]")
    shot, telemetry = argv[0], argv[1]
    options = {"--fps": None, "--frame-count": None, "--frames": "7"}
    rest = argv[2:]
    while rest:
        if rest[0] not in options or len(rest) < 2:
            fail_usage("unknown or incomplete option '%s'" % rest[0])
        options[rest[0]] = rest[1]
        rest = rest[2:]

    import bpy  # only inside Blender
    import numpy
    # Blender 3.4's glTF importer uses numpy.bool, which numpy 1.24 (Debian 12) removed (the
    # importer of Blender 3.5 no longer does): the alias back, as numpy had it.
    if "bool" not in numpy.__dict__:
        numpy.bool = bool
    from mathutils import Matrix, Quaternion

    failures = []
    gltf = read_gltf_json(shot)
    extras = gltf.get("asset", {}).get("extras", {}).get("guidesim")
    if extras is None:
        fail_usage("'%s' has no asset.extras.guidesim" % shot)
    fps = float(extras["fps"])
    frame_count = int(extras["frame_count"])
    first_frame = int(extras.get("first_frame", 0))
    if options["--fps"] is not None and abs(float(options["--fps"]) - fps) > 1e-9:
        failures.append("fps: the file says %g, the scene %s" % (fps, options["--fps"]))
    if options["--frame-count"] is not None and int(options["--frame-count"]) != frame_count:
        failures.append("frame_count: the file says %d, the scene %s"
                        % (frame_count, options["--frame-count"]))
    if abs(fps - round(fps)) > 1e-9:
        fail_usage("fps %g is not a whole number: Blender's importer places keys by the "
                   "scene's integer fps" % fps)

    scene = bpy.context.scene
    scene.render.fps = int(round(fps))
    scene.render.fps_base = 1.0
    # The factory scene's objects (cube, camera, light) would be taken for bodies.
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    start = time.time()
    result = bpy.ops.import_scene.gltf(filepath=os.path.abspath(shot))
    import_seconds = time.time() - start
    if "FINISHED" not in result:
        failures.append("the import did not finish: %s" % result)

    node_names = [n.get("name", "") for n in gltf["nodes"]]
    body_names = [name for name in node_names if not name.startswith("guidesim.")]
    objects = {}
    for name in body_names:
        obj = bpy.data.objects.get(name)
        if obj is None:
            failures.append("body '%s': no object of that name after the import" % name)
        else:
            objects[name] = obj

    # The frame range: every body's keys from first_frame to the last frame.
    last_frame = first_frame + frame_count - 1
    for name, obj in objects.items():
        ad = obj.animation_data
        if ad is None or ad.action is None:
            failures.append("body '%s': no animation after the import" % name)
            continue
        lo, hi = ad.action.frame_range
        if abs(lo - first_frame) > 1e-3 or abs(hi - last_frame) > 1e-3:
            failures.append("body '%s': keys span frames %g..%g, expected %d..%d"
                            % (name, lo, hi, first_frame, last_frame))
        for fc in ad.action.fcurves:
            if fc.data_path in ("location", "rotation_quaternion") and \
                    len(fc.keyframe_points) != frame_count:
                failures.append("body '%s': %s[%d] has %d keys, expected %d"
                                % (name, fc.data_path, fc.array_index,
                                   len(fc.keyframe_points), frame_count))

    rows, times = read_telemetry(telemetry)
    if len(times) < 2:
        fail_usage("'%s' has fewer than two times" % telemetry)
    dt = times[1] - times[0]
    # Frames whose time f / fps is a whole number of timesteps.
    candidates = []
    for f in range(first_frame, last_frame + 1):
        k = (f / fps) / dt
        if abs(k - round(k)) < 1e-6 and round(k) * dt <= times[-1] + 1e-9:
            candidates.append((f, round(round(k) * dt, 9)))
    wanted = max(1, int(options["--frames"]))
    if len(candidates) > wanted:
        step = (len(candidates) - 1) / (wanted - 1) if wanted > 1 else 0
        candidates = [candidates[int(round(i * step))] for i in range(wanted)]
    if not candidates:
        failures.append("no frame falls on a whole number of timesteps (dt %g s, fps %g)"
                        % (dt, fps))

    # Blender is Z-up: its importer maps glTF (x, y, z) to (x, -z, y).
    worst_position, worst_angle, compared = 0.0, 0.0, 0
    for f, t in candidates:
        scene.frame_set(f)
        for name, obj in objects.items():
            m = obj.matrix_world
            loc, rot, scale = m.decompose()
            row = rows.get((t, name))
            if row is None:
                if max(abs(s) for s in scale) > 1e-6:
                    failures.append("frame %d: body '%s' has no telemetry row at t = %g (not "
                                    "spawned) but is shown (scale %s)" % (f, name, t, tuple(scale)))
                continue
            if abs(scale[0] - 1) > 1e-4 or abs(scale[1] - 1) > 1e-4 or abs(scale[2] - 1) > 1e-4:
                failures.append("frame %d: body '%s' has scale %s, expected 1"
                                % (f, name, tuple(scale)))
                continue
            p = (loc[0], loc[2], -loc[1])
            q = Quaternion((rot[0], rot[1], rot[3], -rot[2]))  # w, x, y, z back in Y-up
            (px, py, pz), (qw, qx, qy, qz) = row
            dp = math.sqrt((p[0] - px) ** 2 + (p[1] - py) ** 2 + (p[2] - pz) ** 2)
            angle = angle_between((q.w, q.x, q.y, q.z), (qw, qx, qy, qz))
            worst_position = max(worst_position, dp)
            worst_angle = max(worst_angle, angle)
            compared += 1
            if dp > POSITION_TOLERANCE:
                failures.append("frame %d (t = %g s): body '%s' at (%.7f, %.7f, %.7f), the "
                                "telemetry (%.7f, %.7f, %.7f): %.3g m apart"
                                % (f, t, name, p[0], p[1], p[2], px, py, pz, dp))
            if angle > ANGLE_TOLERANCE:
                failures.append("frame %d (t = %g s): body '%s' turned %.4g degrees from the "
                                "telemetry's rotation" % (f, t, name, angle))

    print("blender_check: %s: Blender %s, import %.2f s, fps %g, frames %d..%d, %d bodies, "
          "%d poses compared at frames %s: worst position error %.3g m, worst angle %.3g deg"
          % (shot, bpy.app.version_string, import_seconds, fps, first_frame, last_frame,
             len(objects), compared, [f for f, _ in candidates], worst_position, worst_angle),
          flush=True)
    if compared == 0:
        failures.append("no pose was compared")
    for message in failures[:50]:
        print("blender_check: FAIL: " + message, flush=True)
    if len(failures) > 50:
        print("blender_check: ... and %d more" % (len(failures) - 50), flush=True)
    return 1 if failures else 0


try:
    status = main()
except SystemExit:
    raise
except BaseException:
    traceback.print_exc()
    status = 1
sys.stdout.flush()
os._exit(status)
