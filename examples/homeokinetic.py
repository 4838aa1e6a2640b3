"""The paper's homeokinetic controller in numpy, driving gso's Sphere through gso.Simulation.

Martius, Herrmann & Der (2007): the controller y = tanh(C x + h) (Eq. 1) learns by gradient descent on the
time-loop error E = v^T v (Eqs. 9-11), the world model x' = A y + S(dx) + b (Eq. 5) by the delta rule (Eq. 6),
with the April-2007 program's options as gso's scene defaults (docs/model.md §5): S on the scaled first and second
differences, eta squashed by tanh and clipped, the mean value theorem's Z, the update clips, E^(1/2) scaling,
outlier skip and the bias noise. It is src/control/homeokinetic.cpp's default path, line for line, so it drives
the robot as the C++ controller does (tests/python: the traces agree to round-off).

    PYTHONPATH=build/python /usr/bin/python3 examples/homeokinetic.py scenes/sphere_homeokinetic.yaml 60s out
    build/gso render out
"""
import sys

import numpy as np

import gso


class Homeokinetic:
    def __init__(self, n, m, rng, eps_c=0.1, eps_a=0.1, c_init=1.0, buffersize=50, factor_b=0.2, noise_b=0.001,
                 model_clip=0.01, outlier_factor=5.0, xi2_avg_rate=0.001, xi2_avg_init=0.2, eta_clip=0.5,
                 regularisation=0.001, v_clip=1.0, squashsize=0.01):
        self.n, self.m, self.rng = n, m, rng
        self.eps_c, self.eps_a, self.buffersize = eps_c, eps_a, buffersize
        self.factor_b, self.noise_b, self.model_clip, self.outlier_factor = factor_b, noise_b, model_clip, outlier_factor
        self.xi2_avg_rate, self.xi2_avg, self.eta_clip = xi2_avg_rate, xi2_avg_init, eta_clip
        self.regularisation, self.v_clip, self.squashsize = regularisation, v_clip, squashsize
        self.C, self.h = c_init * np.eye(m, n), np.zeros(m)  # controller (Eq. 1)
        self.A, self.b, self.S = np.eye(n, m), np.zeros(n), np.zeros((n, 2 * n))  # world model (Eq. 5)
        self.x, self.y, self.eta = {}, {}, {}  # the last steps' sensors, motors and eta, by step
        self.t = 0

    def step(self, x):
        t = self.t
        self.x[t] = np.array(x, dtype=float)
        y = np.tanh(self.C @ self.x[t] + self.h)  # Eq. 1, with C and h before this step's learning
        self.y[t] = y
        if t > self.buffersize:
            factor = 0.0 if t == self.buffersize + 1 else 1.0  # the code's zero first factor; no reward
            x1, x2, x3, y1 = self.x[t - 1], self.x[t - 2], self.x[t - 3], self.y[t - 1]
            # Eq. 5 one step back: xi_t = x_t - (A y_{t-1} + b + S d), d the scaled 1st and 2nd differences.
            d = np.concatenate([5.0 * (x1 - x2), 10.0 * (x1 - 2.0 * x2 + x3)])
            xi = self.x[t] - (self.A @ y1 + self.b + self.S @ d)
            # eta_{t-1} = (A^T A)^{-1} A^T xi, the motor change that would have explained xi.
            eta = np.clip(np.linalg.solve(self.A.T @ self.A, self.A.T @ xi), -self.eta_clip, self.eta_clip)
            self.eta[t - 1] = eta
            self.learn_controller(x1, np.tanh(eta), factor)
            self.learn_model(xi, y1, d)
        for old in (t - 4,):  # the code's ring of four
            for history in (self.x, self.y, self.eta):
                history.pop(old, None)
        self.t += 1
        return y

    def learn_controller(self, x, shift, factor):  # Eqs. 9-11
        C, A, h = self.C, self.A, self.h
        R = C @ A
        RRt = R @ R.T + self.regularisation * np.eye(self.m)
        shift = np.clip(shift, -1.0, 1.0)
        z = C @ x + h
        tanh_Z = np.tanh(np.clip(z, -3.0, 3.0) + shift)  # the mean value theorem's Z
        zeta = shift / (1.0 - tanh_Z ** 2)
        chi = np.linalg.solve(RRt, zeta)
        v = np.clip(R.T @ chi, -self.v_clip, self.v_clip)
        rho = 2.0 * tanh_Z * chi * zeta
        dC = np.outer(chi, A @ v) - np.outer(rho, x)
        dh = -rho
        scale = self.eps_c * (0.1 / np.sqrt(v @ v + 1e-6)) * factor  # E^(1/2) scaling (rootE bit 1)
        self.C = C + np.clip(dC * scale, -self.squashsize, self.squashsize)
        self.h = h + np.clip(dh * scale, -10.0 * self.squashsize, 10.0 * self.squashsize)

    def learn_model(self, xi, y_prev, d):  # Eq. 6, the delta rule on xi^T xi
        xi2 = xi @ xi
        self.xi2_avg = (1.0 - self.xi2_avg_rate) * self.xi2_avg + self.xi2_avg_rate * xi2
        if xi2 > self.outlier_factor * self.xi2_avg:
            return  # an outlier (a collision) would wreck the model
        rate = self.eps_a * 0.1 / np.sqrt(xi2 + 1e-6)  # rootE bit 2
        clip = self.model_clip
        self.A = self.A + np.clip(np.outer(rate * xi, y_prev), -clip, clip)
        self.S = self.S + np.clip(np.outer(rate * xi, d), -clip, clip)
        noise = np.array([self.rng.uniform(-self.noise_b, self.noise_b) for _ in range(self.n)])
        self.b = self.b + np.clip(rate * self.factor_b * xi + noise, -clip, clip)


def run(scene, duration, out, seed=None):
    """The scene's robot driven by the numpy controller, which draws its noise from the run's controller stream as
    the C++ controller does; returns the run (gso.Run)."""
    with gso.Simulation(scene, seed=seed, duration=duration, out=out) as sim:
        _, controller_stream, _ = gso.streams(sim.seed)
        controller = Homeokinetic(sim.num_sensors, sim.num_motors, controller_stream)
        while not sim.done:
            sim.step(controller.step(sim.observe()["seen_sensors"]))
    return sim.run


if __name__ == "__main__":
    r = run(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "60s", sys.argv[3] if len(sys.argv) > 3 else None)
    print(f"{r.dir}: mean speed {r.summary['mean_speed']:.3f} m/s over {r.summary['simulated_time']:.0f} s")
