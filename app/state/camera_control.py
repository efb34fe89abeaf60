"""Orbit, pan and zoom as pure functions Camera -> Camera (testable without a window).

Orbit turns the eye about the target on a sphere (yaw about the world up, pitch
kept short of the poles so `up` never lines up with the view direction); pan
moves eye and target together in the view plane; zoom scales the distance.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from app.arrays import unit_or, vec3
from app.model.scene import Camera, Light, LightType, Projection, Vec3

ORBIT_DEGREES_PER_PIXEL = 0.4
MAX_PITCH = 89.0
MIN_DISTANCE = 0.05
MAX_DISTANCE = 500.0
# The orthographic view's height: zoom scales it, within these.
MIN_ORTHO_HEIGHT = 0.1
MAX_ORTHO_HEIGHT = 50.0
# A press that moves less than this (pixels) before release is a click.
DRAG_THRESHOLD_PX = 3.0
# Wheel notches less than this far apart (seconds) are one gesture, one undo step.
ZOOM_BURST_S = 0.6


def drag_delta(pressed_now: bool, moved: bool, press: tuple[float, float],
               mouse: tuple[float, float], delta: tuple[float, float]) -> tuple[float, float]:
    """The mouse motion a drag should use this frame: none in the press frame
    (its delta is the pointer's way from elsewhere, e.g. the panel), none
    while the pointer is still within DRAG_THRESHOLD_PX of the press; then
    the frame's own delta."""
    if pressed_now:
        return 0.0, 0.0
    if not moved and math.hypot(mouse[0] - press[0], mouse[1] - press[1]) < DRAG_THRESHOLD_PX:
        return 0.0, 0.0
    return delta


def orbit(cam: Camera, dx_pixels: float, dy_pixels: float) -> Camera:
    target = np.asarray(cam.target, dtype=float)
    offset = np.asarray(cam.eye, dtype=float) - target
    distance = float(np.linalg.norm(offset))
    if distance < 1e-9:
        return cam
    yaw = math.degrees(math.atan2(offset[0], offset[2])) - dx_pixels * ORBIT_DEGREES_PER_PIXEL
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, offset[1] / distance))))
    pitch = max(-MAX_PITCH, min(MAX_PITCH, pitch + dy_pixels * ORBIT_DEGREES_PER_PIXEL))
    y, p = math.radians(yaw), math.radians(pitch)
    new_offset = distance * np.array([math.cos(p) * math.sin(y), math.sin(p),
                                      math.cos(p) * math.cos(y)])
    return replace(cam, eye=vec3(target + new_offset), up=(0.0, 1.0, 0.0))


def pan(cam: Camera, dx_pixels: float, dy_pixels: float, view_height_pixels: int) -> Camera:
    eye = np.asarray(cam.eye, dtype=float)
    target = np.asarray(cam.target, dtype=float)
    # A degenerate camera (eye on the target, up along the view) pans nowhere:
    # a zero vector stays zero instead of turning into NaN.
    forward = unit_or(target - eye, (0.0, 0.0, 0.0))
    right = unit_or(np.cross(forward, np.asarray(cam.up, dtype=float)), (0.0, 0.0, 0.0))
    up = np.cross(right, forward)
    distance = float(np.linalg.norm(target - eye))
    # World units per pixel at the target's depth, so the scene follows the mouse.
    world_height = cam.ortho_height if cam.projection is Projection.ORTHOGRAPHIC \
        else 2.0 * distance * math.tan(math.radians(cam.fov_y) / 2.0)
    per_pixel = world_height / max(view_height_pixels, 1)
    shift = (-dx_pixels * right + dy_pixels * up) * per_pixel
    return replace(cam, eye=vec3(eye + shift), target=vec3(target + shift))


def zoom(cam: Camera, wheel_steps: float) -> Camera:
    """Closer by 10% a notch. An orthographic picture does not depend on the
    eye's distance: there the view's height shrinks instead."""
    if cam.projection is Projection.ORTHOGRAPHIC:
        height = cam.ortho_height * 0.9 ** wheel_steps
        return replace(cam, ortho_height=max(MIN_ORTHO_HEIGHT, min(MAX_ORTHO_HEIGHT, height)))
    eye = np.asarray(cam.eye, dtype=float)
    target = np.asarray(cam.target, dtype=float)
    offset = eye - target
    distance = float(np.linalg.norm(offset))
    if distance < 1e-9:
        return cam
    new_distance = max(MIN_DISTANCE, min(MAX_DISTANCE, distance * 0.9 ** wheel_steps))
    return replace(cam, eye=vec3(target + offset * (new_distance / distance)))


def orbit_light(light: Light, center: Vec3, degrees: float) -> Light:
    """Turn a light about the vertical axis through `center` (the animation)."""
    a = math.radians(degrees)
    c, s = math.cos(a), math.sin(a)

    def turn(v: Vec3) -> Vec3:
        return (c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2])

    if light.type is LightType.DIRECTIONAL:
        return replace(light, direction=turn(light.direction))
    if light.type in (LightType.POINT, LightType.SPOT):
        rel = (light.position[0] - center[0], light.position[1] - center[1],
               light.position[2] - center[2])
        r = turn(rel)
        moved = replace(light, position=(r[0] + center[0], r[1] + center[1], r[2] + center[2]))
        return replace(moved, direction=turn(light.direction)) if light.type is LightType.SPOT \
            else moved
    return light
