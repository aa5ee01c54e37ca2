"""The agent's car: kinematic bicycle model with spring-loaded pedals and a rate-limited wheel.

Contract: `AgentCar(cfg)` holds the pose of the rear axle (`rx`, `ry`), heading `theta` (rad,
counter-clockwise from east), speed `v` (m/s, never negative), steering-wheel angle `wheel` and
its desired angle `wheel_target` (deg, + left), pedals `throttle` / `brake` (percent).
`apply(name, args)` validates and records one action for the coming tick; `step(dt)` integrates
one tick: the wheel moves towards its target by at most steer_rate*dt, the road-wheel angle is
wheel/steering_ratio, longitudinal acceleration is
    throttle/100 * min(max_accel, P/v) - brake/100 * max_decel - (rolling + drag v^2)
and the rear axle follows the exact circular arc of radius wheelbase / tan(road-wheel angle).
After the step both pedals spring back to zero unless applied again before the next step.
The car's centre (used by percepts and collisions) is half a wheelbase ahead of the rear axle.
"""

from __future__ import annotations

import math
import numbers

from .config import _digits
from .vocabulary import ARITY

LENGTH, WIDTH = 4.5, 1.8
ROLLING = 0.1            # m/s^2
DRAG = 0.0006            # 1/m  (times v^2)
POWER = 60.0             # W/kg: engine power over mass, limits acceleration at speed


class ActionError(ValueError):
    """An action the simulator cannot execute: unknown name, wrong arity, arguments not a tuple or
    list, or an argument that is not a finite real number (bool, a symbol, NaN, infinity, an integer
    too large for a float).  The message names the action and the offending value."""


def _show(x) -> str:
    if isinstance(x, int) and not isinstance(x, bool) and x.bit_length() > 200:
        return f"an integer of {_digits(x)} digits"
    r = repr(x)
    return r if len(r) <= 60 else r[:57] + "..."


class AgentCar:
    def __init__(self, cfg: dict):
        a = cfg["agent"]
        self.L = a["wheelbase"]
        self.ratio = a["steering_ratio"]
        self.rate = a["steer_rate"]
        self.max_wheel = a["max_wheel"]
        self.max_throttle = a["max_throttle"]
        self.max_accel = a["max_accel"]
        self.max_decel = a["max_decel"]
        self.rx = self.ry = self.theta = 0.0
        self.v = a["speed"]
        self.wheel = 0.0
        self.wheel_target = 0.0
        self.throttle = 0.0
        self.brake = 0.0
        self._pedals_set = False
        self.crashed = False

    def place(self, cx: float, cy: float, theta: float, v: float) -> None:
        """Put the car's centre at (cx, cy) heading theta."""
        self.theta = theta
        self.rx = cx - 0.5 * self.L * math.cos(theta)
        self.ry = cy - 0.5 * self.L * math.sin(theta)
        self.v = v

    @property
    def cx(self) -> float:
        return self.rx + 0.5 * self.L * math.cos(self.theta)

    @property
    def cy(self) -> float:
        return self.ry + 0.5 * self.L * math.sin(self.theta)

    @staticmethod
    def _number(name: str, args: tuple) -> float:
        """The argument as a float: any finite real number (Python or numpy; not bool)."""
        x = args[0]
        if type(x) is not float and type(x) is not int and \
                (isinstance(x, bool) or not isinstance(x, numbers.Real)):  # numpy ints and floats are Real, numpy bools not
            raise ActionError(f"{name} needs a finite number, got {_show(x)}")
        try:
            f = float(x)
        except (OverflowError, ValueError, TypeError):
            raise ActionError(f"{name} needs a finite number, got {_show(x)} (too large)") from None
        if not math.isfinite(f):
            raise ActionError(f"{name} needs a finite number, got {_show(x)}")
        return f

    def apply(self, name: str, args: tuple) -> None:
        if not isinstance(name, str) or name not in ARITY:
            raise ActionError(f"unknown action {_show(name)}; known actions: {', '.join(ARITY)}")
        if not isinstance(args, (tuple, list)):
            raise ActionError(f"{name}: the arguments must be a tuple (or list), got {type(args).__name__} {_show(args)}")
        args = tuple(args)
        if len(args) != ARITY[name]:
            raise ActionError(f"{name} takes {ARITY[name]} argument(s), got {len(args)}: {_show(args)}")
        if name == "*gas":
            self.throttle = min(max(self._number(name, args), 0.0), 100.0, self.max_throttle)
            self.brake = 0.0
            self._pedals_set = True
        elif name == "*brake":
            self.brake = min(max(self._number(name, args), 0.0), 100.0)
            self.throttle = 0.0
            self._pedals_set = True
        elif name == "*cruise":
            self.throttle = self.brake = 0.0
            self._pedals_set = True
        elif name == "*steer":
            a = self._number(name, args)
            self.wheel_target = min(max(a, -self.max_wheel), self.max_wheel)
        else:
            self.wheel_target = 0.0

    def accel(self) -> float:
        v = self.v
        engine = min(self.max_accel, POWER / v) if v > 0.1 else self.max_accel
        a = self.throttle / 100.0 * engine - self.brake / 100.0 * self.max_decel
        if v > 0.0 or a > 0.0:
            a -= ROLLING + DRAG * v * v
        return a

    def step(self, dt: float) -> None:
        if not self._pedals_set:
            self.throttle = self.brake = 0.0       # spring-loaded pedals
        self._pedals_set = False
        if self.crashed:
            self.v = 0.0
            self.throttle = self.brake = 0.0
            return
        dw = self.wheel_target - self.wheel
        lim = self.rate * dt
        self.wheel += max(-lim, min(lim, dw))
        v0 = self.v
        v1 = max(0.0, v0 + self.accel() * dt)
        dist = 0.5 * (v0 + v1) * dt
        self.v = v1
        delta = math.radians(self.wheel / self.ratio)
        if abs(delta) < 1e-9:
            self.rx += dist * math.cos(self.theta)
            self.ry += dist * math.sin(self.theta)
            return
        R = self.L / math.tan(delta)                # signed: + turns left
        dth = dist / R
        # exact arc of the rear axle: chord at the mean heading
        chord = 2.0 * R * math.sin(dth / 2.0)
        mid = self.theta + dth / 2.0
        self.rx += chord * math.cos(mid)
        self.ry += chord * math.sin(mid)
        self.theta = math.atan2(math.sin(self.theta + dth), math.cos(self.theta + dth))

    def corners(self):
        """The car body's four corners (world coordinates)."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        cx, cy = self.cx, self.cy
        hl, hw = LENGTH / 2, WIDTH / 2
        return [(cx + c * fx - s * ly, cy + s * fx + c * ly)
                for fx, ly in ((hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw))]
