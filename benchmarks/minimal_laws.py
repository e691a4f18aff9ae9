"""Hand-written minimal numpy + Pinocchio versions of each controller's law, for
``bench_controllers.py``: what one would write for one robot and one setting, without
argument checks, telemetry, options or singularity handling. Each is a closure
``update(t, q, v, force) -> tau`` on the same reference and gains as the library's controller
it stands beside.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from scipy.linalg import expm

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def computed_torque(model, reference, kp=100.0, kd=20.0):
    """``rnea(q, v, a_d - kd (v - v_d) - kp (q - q_d))``."""
    m, d = model.pinocchio_model, model.pinocchio_model.createData()

    def update(t, q, v, force):
        q_d, v_d, a_d = reference.evaluate(t)
        return pin.rnea(m, d, q, v, a_d - kd * (v - v_d) - kp * (q - q_d))

    return update


def sliding_adaptive(model, reference, k=10.0, lam=10.0, gain=1000.0, columns=None, dt=1e-3):
    """Two-call Slotine-Li regressor, right-endpoint adaptation, ``Y a - K s``."""
    m, d = model.pinocchio_model, model.pinocchio_model.createData()
    estimate = np.array(model.parameters())
    if columns is not None:
        estimate = estimate[columns]
    zeros, root5 = np.zeros(model.nv), math.sqrt(5.0)

    def update(t, q, v, force):
        nonlocal estimate
        q_d, v_d, a_d = reference.evaluate(t)
        v_r = v_d - lam * (q - q_d)
        a_r = a_d - lam * (v - v_d)
        y = 1.25 * pin.computeJointTorqueRegressor(m, d, q, (v + v_r) / root5, 0.8 * a_r)
        y -= 0.25 * pin.computeJointTorqueRegressor(m, d, q, v - v_r, zeros)
        if columns is not None:
            y = y[:, columns]
        s = v - v_r
        estimate = estimate - dt * gain * (y.T @ s)
        return y @ estimate - k * s

    return update


def sliding_robust(model, reference, bound, lam=50.0, eta=1.0, dt=1e-3, d_max=None):
    """Boundary-layer sliding control with a constant F, or ``F(q) = |H^-1 J_ee^T| d_max``."""
    m, d = model.pinocchio_model, model.pinocchio_model.createData()
    frame = m.getFrameId(model.ee_frame)
    decay = math.exp(-lam * dt)
    phi = np.ones(model.nv)

    def update(t, q, v, force):
        nonlocal phi
        q_d, v_d, a_d = reference.evaluate(t)
        e, de = q - q_d, v - v_d
        s = de + lam * e
        if d_max is None:
            f = bound
        else:
            mass = pin.crba(m, d, q)
            jacobian = pin.computeFrameJacobian(m, d, q, frame, pin.ReferenceFrame.LOCAL)[:3]
            f = np.abs(np.linalg.solve(mass, jacobian.T)) @ d_max
        phi = decay * phi + (1.0 - decay) * (f + eta) / lam
        u = a_d - lam * de - lam * phi * np.clip(s / phi, -1.0, 1.0)
        return pin.rnea(m, d, q, v, u)

    return update


def _task_terms(m, d, frame, q, v):
    pin.computeAllTerms(m, d, q, v)
    p = pin.updateFramePlacement(m, d, frame).translation
    jacobian = pin.getFrameJacobian(m, d, frame, LWA)[:3]
    drift = pin.getFrameClassicalAcceleration(m, d, frame, LWA).linear
    h_inv_jt = np.linalg.solve(d.M, jacobian.T)
    hp = np.linalg.inv(jacobian @ h_inv_jt)
    jbar_t = hp @ h_inv_jt.T
    cp = jbar_t @ (d.nle - d.g) - hp @ drift
    return p, jacobian @ v, jacobian, hp, cp, jbar_t @ d.g


def impedance(model, reference, stiffness, damping):
    """``J^T (Hp a_d + D (v_d - p') - K (p - p_d) + Cp p' + Gp)``."""
    m, d = model.pinocchio_model, model.pinocchio_model.createData()
    frame = m.getFrameId(model.ee_frame)
    k, b = np.diag(stiffness), np.diag(damping)

    def update(t, q, v, force):
        p, dp, jacobian, hp, cp, gp = _task_terms(m, d, frame, q, v)
        p_d, v_d, a_d = reference.evaluate(t)
        return jacobian.T @ (hp @ a_d + b @ (v_d - dp) - k @ (p - p_d) + cp + gp)

    return update


def parallel_force(model, reference, f_d, hm, damping, stiffness, ka, kv, dt=1e-3):
    """Force filter (exact ZOH), shifted reference, ``J^T (Hp u0 + Cp p' + Gp + f)``."""
    m, d = model.pinocchio_model, model.pinocchio_model.createData()
    frame = m.getFrameId(model.ee_frame)
    hm_inv_d, hm_inv_k = damping / hm * np.eye(3), stiffness / hm * np.eye(3)
    block = np.zeros((9, 9))
    block[:3, 3:6], block[3:6, 3:6], block[3:6, 6:] = np.eye(3), -kv / ka * np.eye(3), np.eye(3) / ka
    exponential = expm(block * dt)
    phi, gamma = exponential[:6, :6], exponential[:6, 6:]
    state, held = np.zeros(6), np.zeros(3)

    def update(t, q, v, force):
        nonlocal state, held
        state = phi @ state + gamma @ held
        error = f_d - force
        a_f = error / ka - kv / ka * state[3:]
        p_d, v_d, a_d = reference.evaluate(t)
        p, dp, jacobian, hp, cp, gp = _task_terms(m, d, frame, q, v)
        u0 = a_d + a_f + hm_inv_d @ (v_d + state[3:] - dp) - hm_inv_k @ (p - p_d - state[:3])
        held = error
        return jacobian.T @ (hp @ u0 + cp + gp + force)

    return update


def hybrid_force(model, reference, f_d, omega_p, omega_f, kp, kd, kf, kdf, engage=1.0, release=0.1):
    """Contact switch, ``J^T (Hp Omega_p u_p + Cp p' + Gp + Omega_f u_f)`` in contact."""
    m, d = model.pinocchio_model, model.pinocchio_model.createData()
    frame = m.getFrameId(model.ee_frame)
    engaged = False

    def update(t, q, v, force):
        nonlocal engaged
        normal = np.linalg.norm(omega_f @ force)
        engaged = normal >= (release if engaged else engage)
        p_d, v_d, a_d = reference.evaluate(t)
        p, dp, jacobian, hp, cp, gp = _task_terms(m, d, frame, q, v)
        u_p = a_d + kd * (v_d - dp) - kp * (p - p_d)
        if engaged:
            u_f = f_d + kf * (f_d - force) - kdf * dp
            return jacobian.T @ (hp @ (omega_p @ u_p) + cp + gp + omega_f @ u_f)
        return jacobian.T @ (hp @ u_p + cp + gp)

    return update
