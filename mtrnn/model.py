"""Multiple-timescale RNN (MTRNN) of Arie et al. (2011) Sec 2.2.3-2.2.4, Eq 3-10.

Units: input-output (IO) units in one softmax group per TPM (P 100, Vd 36, Vv 144), fast context
(100, tau 2) and slow context (50, tau 10). Among the slow units, `n_is` intention units whose
initial potentials are learned, one row per action program and shared by the robot's own and
the demonstrator's sequences of that action (the paper averages per-sequence updates of Eq 10;
a shared parameter is the same thing), and `n_mode` units whose potential is clamped to +100
(self) or -100 (demonstrator) for the whole sequence. Every other initial potential is 0.

Euler form of Eq 3 with Eq 4-5, for t = 0 .. T-2:

    a_c(t)   = W_in q(t) + W_cc y_c(t) + b_c           (context input; q: IO input, Eq 5)
    u_c(t+1) = (1 - 1/tau_c) u_c(t) + a_c(t) / tau_c,   y_c = sigmoid(u_c)
    a_o(t)   = W_out y_c(t) + W_oo q(t) + b_o
    u_o(t+1) = (1 - 1/tau_o) u_o(t) + a_o(t) / tau_o,   y_o = softmax per IO group  (Eq 4)

so y_o(t) is the prediction of q(t). Open loop feeds q(t) = the TPM code of the real input;
closed loop ("mental simulation") feeds q(t) = y_o(t). Which unit groups connect is the
config's `connections` (target <- source); the default is Yamashita & Tani's (2008): IO <-> fast
<-> slow, with no IO <-> slow and no IO -> IO links. Frozen masks are buffers; weights, biases
and the IS table are parameters.

`step` is the one written definition of the dynamics. Training and the initial-state
gradients of planning and recognition run through a backend (`mtrnn.backends`): autograd
through `step` (torch, any device) or hand-written backward passes of Eq 8-10 (numba, the CPU
fast path), checked against each other by `tests/test_backends.py`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch

GROUPS = ("io", "fast", "slow")
DEFAULT_CONNECTIONS = (("io", "fast"), ("fast", "io"), ("fast", "fast"), ("fast", "slow"),
                       ("slow", "fast"), ("slow", "slow"))


def connection_problems(key: str, connections) -> list[str]:
    """The config check of connections under `key`: [target, source] pairs of `GROUPS`."""
    return [f"{key}: {list(c)} must be [target, source] with groups {', '.join(GROUPS)}"
            for c in connections if len(c) != 2 or any(g not in GROUPS for g in c)]


def connection_blocks(connections, n_fast: int, n_ctx: int, n_io: int) -> dict[str, torch.Tensor]:
    """Where the weights of `connections` ([target, source] pairs of `GROUPS`) lie in each
    weight matrix: boolean masks by parameter name, W_in (C, N), W_cc (C, C), W_out (N, C) and
    W_oo (N, N), rows the targets. The model's connectivity and `MTRNN.block_masks` alike."""
    ctx = {"fast": slice(0, n_fast), "slow": slice(n_fast, n_ctx)}
    out = {"W_in": torch.zeros(n_ctx, n_io, dtype=torch.bool),
           "W_cc": torch.zeros(n_ctx, n_ctx, dtype=torch.bool),
           "W_out": torch.zeros(n_io, n_ctx, dtype=torch.bool),
           "W_oo": torch.zeros(n_io, n_io, dtype=torch.bool)}
    for target, source in connections:
        if (target, source) == ("io", "io"):
            out["W_oo"][:] = True
        elif target == "io":
            out["W_out"][:, ctx[source]] = True
        elif source == "io":
            out["W_in"][ctx[target]] = True
        else:
            out["W_cc"][ctx[target], ctx[source]] = True
    return out


@dataclass
class MTRNNConfig:
    io_groups: tuple[int, ...] = (100, 36, 144)
    n_fast: int = 100
    n_slow: int = 50
    tau_io: float = 1.0
    tau_fast: float = 2.0
    tau_slow: float = 10.0
    n_is: int = 2
    n_mode: int = 2
    mode_potential: float = 100.0
    connections: list[list[str]] = field(default_factory=lambda: [list(c) for c in
                                                                   DEFAULT_CONNECTIONS])
    init_scale: float = 0.1
    # IS rows start at the corners +-is_init of the IS square picked from the teaching data
    # ("corners", mtrnn.layout; applied by mtrnn.trainer.build, which has the data), or
    # uniform in [-is_init, is_init] (seeded; "random")
    is_layout: str = "corners"
    is_init: float = 2.0
    # Initial self-excitation of the IS units (bias -w/2 centres them): a latch-like start so
    # the intention survives the ~60 steps to where the actions branch. 0 disables.
    is_self_weight: float = 8.0
    seed: int = 0                 # the weights' initialisation (seeds 0-7 measured: README)

    def validate(self) -> list[str]:
        problems = []
        for name in ("tau_io", "tau_fast", "tau_slow"):
            if getattr(self, name) < 1:
                problems.append(f"{name} must be >= 1 (Euler step of Eq 3), got "
                                f"{getattr(self, name)}")
        for name in ("n_fast", "n_slow", "n_is", "n_mode"):
            if not 1 <= getattr(self, name) <= 4096:
                problems.append(f"{name} must be in 1..4096, got {getattr(self, name)}")
        if self.n_is + self.n_mode > self.n_slow:
            problems.append("n_is + n_mode must fit in n_slow")
        if self.init_scale < 0 or self.is_init <= 0:
            problems.append(f"init_scale must be >= 0 and is_init > 0, got {self.init_scale}, "
                            f"{self.is_init}")
        problems += connection_problems("connections", self.connections)
        if self.is_layout not in ("random", "corners"):
            problems.append(f"is_layout must be random or corners, got {self.is_layout!r}")
        if not self.io_groups or any(not 1 <= n <= 10_000 for n in self.io_groups):
            problems.append(f"io_groups must be sizes in 1..10000, got {list(self.io_groups)}")
        return problems


class MTRNN(torch.nn.Module):
    def __init__(self, cfg: MTRNNConfig, n_actions: int):
        super().__init__()
        problems = cfg.validate()
        if problems:
            raise ValueError("invalid MTRNN config: " + "; ".join(problems))
        self.cfg = cfg
        self.n_io = sum(cfg.io_groups)
        self.n_ctx = cfg.n_fast + cfg.n_slow
        nf, C, N = cfg.n_fast, self.n_ctx, self.n_io
        gen = torch.Generator().manual_seed(cfg.seed)

        def mat(rows, cols):
            return torch.nn.Parameter(
                (torch.rand(rows, cols, generator=gen, dtype=torch.float64) * 2 - 1)
                * cfg.init_scale)

        conn = {tuple(c) for c in cfg.connections}
        for n, m in connection_blocks(conn, nf, C, N).items():
            self.register_buffer("m" + n[1:], m.double())
        self.has_oo = ("io", "io") in conn
        self.W_in = mat(C, N)
        self.W_cc = mat(C, C)
        self.W_out = mat(N, C)
        self.W_oo = mat(N, N)
        self.b_c = torch.nn.Parameter(torch.zeros(C, dtype=torch.float64))
        self.b_o = torch.nn.Parameter(torch.zeros(N, dtype=torch.float64))
        # Distinct random starts break the symmetry between actions that share a first half.
        self.IS = torch.nn.Parameter(
            (torch.rand(n_actions, cfg.n_is, generator=gen, dtype=torch.float64) * 2 - 1)
            * cfg.is_init)
        with torch.no_grad():
            idx = torch.arange(self.n_ctx)[nf:nf + cfg.n_is]
            if cfg.is_self_weight:
                self.W_cc[idx, idx] = cfg.is_self_weight
                self.b_c[idx] = -cfg.is_self_weight / 2
            for w, m in ((self.W_in, self.m_in), (self.W_cc, self.m_cc),
                         (self.W_out, self.m_out), (self.W_oo, self.m_oo)):
                w.mul_(m)
        tau = torch.tensor([cfg.tau_fast] * nf + [cfg.tau_slow] * cfg.n_slow, dtype=torch.float64)
        self.register_buffer("tau_c", tau)
        self.is_idx = slice(nf, nf + cfg.n_is)
        self.mode_idx = slice(nf + cfg.n_is, nf + cfg.n_is + cfg.n_mode)
        bounds, s = [], 0
        for n in cfg.io_groups:
            bounds.append((s, s + n))
            s += n
        self.bounds = bounds

    # -- pieces --------------------------------------------------------------------------------
    def softmax_groups(self, u: torch.Tensor) -> torch.Tensor:
        return torch.cat([torch.softmax(u[..., a:b], -1) for a, b in self.bounds], -1)

    def initial_potential(self, is_values: torch.Tensor, mode: torch.Tensor) -> torch.Tensor:
        """u_c(0) for a batch: IS rows (B, n_is), mode (B,) +1 self / -1 demonstrator."""
        B = is_values.shape[0]
        u = torch.zeros(B, self.n_ctx, dtype=is_values.dtype, device=is_values.device)
        rows = torch.arange(B, device=u.device)[:, None]
        cols = torch.arange(self.n_ctx, device=u.device)[self.is_idx][None]
        u = u.index_put((rows, cols), is_values) if self.cfg.n_is else u
        u[:, self.mode_idx] = (mode.to(u)[:, None] * self.cfg.mode_potential)
        return u

    def weight_masks(self) -> dict[str, torch.Tensor]:
        """The connectivity mask of each weight matrix, by parameter name."""
        return {"W_in": self.m_in, "W_cc": self.m_cc, "W_out": self.m_out, "W_oo": self.m_oo}

    def block_masks(self, connections=(), biases=()) -> dict[str, torch.Tensor]:
        """Where, in each parameter (by name), the weights of `connections` ([target, source]
        pairs of `GROUPS`, as `MTRNNConfig.connections`) and the biases of the groups
        `biases` are: boolean masks of the parameters' shapes, for the parameters they touch."""
        nf = self.cfg.n_fast
        out = {n: m for n, m in
               connection_blocks(connections, nf, self.n_ctx, self.n_io).items() if m.any()}
        ctx = {"fast": slice(0, nf), "slow": slice(nf, self.n_ctx)}
        for g in biases:
            name, index = ("b_o", slice(None)) if g == "io" else ("b_c", ctx[g])
            out.setdefault(name, torch.zeros(getattr(self, name).shape, dtype=torch.bool))
            out[name][index] = True
        return out

    def masked_weights(self):
        return (self.W_in * self.m_in, self.W_cc * self.m_cc, self.W_out * self.m_out,
                self.W_oo * self.m_oo)

    # -- generation (autograd-capable; used for imagery, planning and acting) ------------------
    def init_state(self, is_values: torch.Tensor, mode: torch.Tensor) -> dict:
        u_c = self.initial_potential(is_values, mode)
        B = u_c.shape[0]
        return {"u_c": u_c, "u_o": torch.zeros(B, self.n_io, dtype=u_c.dtype,
                                               device=u_c.device), "mode": mode}

    def step(self, state: dict, x_io: torch.Tensor, weights: tuple | None = None,
             ) -> tuple[dict, torch.Tensor]:
        """One step from state (u_c(t), u_o(t)) and IO input x(t) -> (state t+1, y_o(t+1)).
        `weights`: `masked_weights()`, taken once by a caller that steps many times."""
        W_in, W_cc, W_out, W_oo = weights or self.masked_weights()
        u_c, u_o = state["u_c"], state["u_o"]
        y_c = torch.sigmoid(u_c)
        a_c = x_io @ W_in.T + y_c @ W_cc.T + self.b_c
        u_c1 = (1 - 1 / self.tau_c) * u_c + a_c / self.tau_c
        mode_pot = state["mode"].to(u_c)[:, None] * self.cfg.mode_potential
        u_c1 = torch.cat([u_c1[:, :self.mode_idx.start],
                          mode_pot.expand(-1, self.cfg.n_mode),
                          u_c1[:, self.mode_idx.stop:]], 1)
        a_o = y_c @ W_out.T + self.b_o
        if self.has_oo:           # IO -> IO links exist (none in the paper's network)
            a_o = a_o + x_io @ W_oo.T
        u_o1 = (1 - 1 / self.cfg.tau_io) * u_o + a_o / self.cfg.tau_io
        return {"u_c": u_c1, "u_o": u_o1, "mode": state["mode"]}, self.softmax_groups(u_o1)

    def closed_loop(self, is_values: torch.Tensor, mode: torch.Tensor, x0: torch.Tensor,
                    steps: int) -> dict[str, torch.Tensor]:
        """Mental simulation: from IO input x0 (B, N) feed each prediction back as the next
        input. Returns the whole history: y_o (B, steps, N) with y_o[:, 0] = x0, u_c, y_c."""
        state = self.init_state(is_values, mode)
        x, w = x0, self.masked_weights()
        ys, ucs = [x0], [state["u_c"]]
        for _ in range(steps - 1):
            state, x = self.step(state, x, w)
            ys.append(x)
            ucs.append(state["u_c"])
        u_c = torch.stack(ucs, 1)
        return {"y_o": torch.stack(ys, 1), "u_c": u_c, "y_c": torch.sigmoid(u_c)}

    def open_loop(self, is_values: torch.Tensor, mode: torch.Tensor, q: torch.Tensor,
                  ) -> dict[str, torch.Tensor]:
        """Feed the real codes q (B, T, N); y_o[:, t] predicts q[:, t] (y_o[:, 0] = q[:, 0])."""
        state = self.init_state(is_values, mode)
        ys, ucs, w = [q[:, 0]], [state["u_c"]], self.masked_weights()
        for t in range(q.shape[1] - 1):
            state, y = self.step(state, q[:, t], w)
            ys.append(y)
            ucs.append(state["u_c"])
        u_c = torch.stack(ucs, 1)
        return {"y_o": torch.stack(ys, 1), "u_c": u_c, "y_c": torch.sigmoid(u_c)}
