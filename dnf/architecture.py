"""Many Amari fields stepped together (Erlhagen 2014 Eq 1-3, 10-11; Silva 2016 Eq 1-4).

Each field obeys, by Euler steps of dt,

    tau du/dt = -u + h + S_ext + S_coupling + sum_x' w(x - x') f(u(x'))  (+ noise)

with f the sigmoid 1 / (1 + exp(-beta (u - threshold))) or Amari's step. Fields of the same
size are stacked into one (F, n) tensor per bank, so the lateral interaction of a bank is one
matrix product (one GEMM when its fields share a kernel, a batched one otherwise). Couplings
are a single (neurons x populations) matrix applied to the vector of which populations are
suprathreshold (the source's gate g_j of Erlhagen 2014 Eq 10). `run` returns the whole
history; every reading (winners, bumps) is a function of it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from dnf.config import ArchitectureConfig, ArchitectureError
from dnf.hebbian import hebbian_
from dnf.projection import Projection


@dataclass
class _Bank:
    fields: list[int]          # indices into cfg.fields
    n: int
    offset: int                # first neuron in the flat state
    kernel: torch.Tensor       # (n, n) shared, or (F, n, n)
    shared: bool


class Architecture:
    def __init__(self, cfg: ArchitectureConfig, seed: int = 0, dtype=torch.float32):
        cfg = cfg.check().expanded()
        self.cfg, self.dtype = cfg, dtype
        self.gen = torch.Generator().manual_seed(seed)
        def geometry(f):
            return (f.size, tuple(f.shape), f.circular)

        order = sorted(range(len(cfg.fields)), key=lambda i: geometry(cfg.fields[i]))
        self.banks: list[_Bank] = []
        self.slices: dict[str, slice] = {}
        off = 0
        by_geom: dict[tuple, list[int]] = {}   # same size and shape: one product per step
        for i in order:
            by_geom.setdefault(geometry(cfg.fields[i]), []).append(i)
        for (n, _, _), idx in by_geom.items():
            kernels = [cfg.fields[i].kernel for i in idx]
            shared = all(k == kernels[0] for k in kernels)
            xy, periods = cfg.fields[idx[0]].coords(), cfg.fields[idx[0]].periods()
            mats = [torch.as_tensor(k.matrix_at(xy, periods), dtype=dtype) for k in
                    (kernels[:1] if shared else kernels)]
            K = mats[0] if shared else torch.stack(mats)
            self.banks.append(_Bank(idx, n, off, K.contiguous(), shared))
            for j, i in enumerate(idx):
                self.slices[cfg.fields[i].name] = slice(off + j * n, off + (j + 1) * n)
            off += len(idx) * n
        self.N = off

        def per_neuron(attr):
            v = torch.empty(self.N, dtype=dtype)
            for f in cfg.fields:
                v[self.slices[f.name]] = float(getattr(f, attr))
            return v

        self.h0 = per_neuron("h")
        self.rate = per_neuron("tau").reciprocal_() * cfg.dt
        self.beta = per_neuron("beta")
        self.thr = per_neuron("threshold")
        self.noise_amp = per_neuron("noise") * np.sqrt(cfg.dt) * per_neuron("tau").reciprocal()
        self.step_out = torch.zeros(self.N, dtype=torch.bool)
        for f in cfg.fields:
            if f.output == "step":
                self.step_out[self.slices[f.name]] = True
        self.any_step = bool(self.step_out.any())
        self.any_noise = bool(self.noise_amp.any())
        # populations: flat index, window of neurons, gate threshold
        self.pops: list[str] = []
        windows = []
        for f in cfg.fields:
            s = self.slices[f.name]
            xy, half = f.coords(), np.maximum(0.5, f.cell() / 2)
            for p in f.populations:
                inside = np.all(np.abs(xy - f.centre_xy(p)) <= half + 1e-9, axis=1)
                windows.append([s.start + int(j) for j in np.nonzero(inside)[0]])
                self.pops.append(f"{f.name}.{p}")
        width = max((len(w) for w in windows), default=1)
        self.pop_idx = torch.tensor([w + [w[len(w) // 2]] * (width - len(w)) for w in windows],
                                    dtype=torch.long).reshape(len(windows), width)
        self.pop_thr = torch.stack([self.thr[w[0]] for w in windows]) if windows else \
            torch.zeros(0, dtype=dtype)
        self.pop_of = {p: i for i, p in enumerate(self.pops)}
        self.pop_range: dict[str, tuple[int, int]] = {}   # a field's populations: [a, b)
        i = 0
        for f in cfg.fields:
            self.pop_range[f.name] = (i, i + len(f.populations))
            i += len(f.populations)
        # couplings: S_c = C @ g over the populations that are a connection's source
        self.sources = sorted({self.pop_of[c.source] for c in cfg.connections})
        col = {p: j for j, p in enumerate(self.sources)}
        C = torch.zeros(self.N, len(self.sources), dtype=dtype)
        for c in cfg.connections:
            C[:, col[self.pop_of[c.source]]] += c.weight * self.profile(c.target)
        self.Ct = C.t().contiguous()            # (sources, N): a row per source population
        self.src_flat = self.pop_idx[self.sources].reshape(-1) if self.sources else None
        self.src_width = self.pop_idx.shape[1]
        self.src_thr = self.pop_thr[self.sources] if self.sources else None
        self.forget = [(f, self.slices[f.name]) for f in cfg.fields if f.forget is not None]
        # graded couplings: projections between dimensions, Hebbian weights, memory traces
        grid = {f.name: f.grid() for f in cfg.fields}
        self.projections = [(Projection(c, grid[c.source], grid[c.target]),
                             self.slices[c.source], self.slices[c.target], c.weight)
                            for c in cfg.projections]
        # the learned state by name: each weights coupling's W (source x target neurons) and
        # each trace's P, a view into one flat trace vector (all traces stepped at once)
        self.learned: dict[str, torch.Tensor] = {}
        self._weights = []
        for i, c in enumerate(cfg.weights):
            src, tgt = self.slices[c.source], self.slices[c.target]
            self.learned[f"weights.{i}"] = torch.empty(src.stop - src.start,
                                                       tgt.stop - tgt.start, dtype=dtype)
            self._weights.append((f"weights.{i}", c, src, tgt))
        self._P = torch.zeros(self.N, dtype=dtype)
        self._trace_w = torch.zeros(self.N, dtype=dtype)        # feedback weight per neuron
        self._trace_rate = torch.zeros(self.N, dtype=dtype)     # dt / tau_l, always-on traces
        self._gated_traces = []                                 # (slice, window, rate)
        for c in cfg.traces:
            s = self.slices[c.field]
            self.learned[f"trace.{c.field}"] = self._P[s]
            self._trace_w[s] = c.weight
            rate = cfg.dt / c.learn.tau
            if c.learn.window == "always":
                self._trace_rate[s] = rate
            elif c.learn.window != "never":
                self._gated_traces.append((s, c.learn.window, rate))
        self._traces = bool(cfg.traces)
        self._trace_learns = bool(self._trace_rate.any()) or bool(self._gated_traces)
        self.graded = bool(self.projections or self._weights or self._traces)
        self.reset_learned()
        self.reset()

    def reset_learned(self) -> None:
        """Every Hebbian weight and trace back to its `init` (a new learner)."""
        for key, c, _, _ in self._weights:
            self.learned[key].fill_(float(c.init))
        for c in self.cfg.traces:
            self.learned[f"trace.{c.field}"].fill_(float(c.init))

    # -- inputs ------------------------------------------------------------------------------
    def profile(self, target: str, amplitude: float = 1.0, sigma: float | None = None,
                ) -> torch.Tensor:
        """Flat (N,) Gaussian input of `amplitude` at population FIELD.pop (scaled by the
        field's k), at a position FIELD@x (FIELD@row,col on a 2-D field), or uniform over a
        whole FIELD."""
        fname, _, pop = target.replace("@", ".").partition(".")
        if fname not in self.slices:
            raise ArchitectureError(f"input target {target!r}: unknown field {fname!r}")
        f = self.cfg.field(fname)
        out = torch.zeros(self.N, dtype=self.dtype)
        if not pop:
            out[self.slices[fname]] = amplitude * f.k
            return out
        if "@" in target:
            try:
                c = np.array([float(v) for v in target.split("@", 1)[1].split(",")])
            except ValueError:
                c = np.array([])
            if len(c) != f.dims:
                raise ArchitectureError(f"input target {target!r}: {fname} is {f.dims}-D, "
                                        f"give {'FIELD@x' if f.dims == 1 else 'FIELD@row,col'}")
        elif pop in f.populations:
            c = f.centre_xy(pop)
        else:
            raise ArchitectureError(f"input target {target!r}: unknown population {pop!r} of "
                                    f"{fname} (has {f.populations})")
        diff = np.abs(f.coords() - c)
        if f.circular:                        # the shorter way round (cosivina's circularGauss)
            n = np.asarray(f.periods(), float)
            diff = np.minimum(np.mod(diff, n), n - np.mod(diff, n))
        d2 = torch.as_tensor((diff ** 2).sum(1), dtype=self.dtype)
        sig = f.pop_sigma if sigma is None else sigma
        out[self.slices[fname]] = amplitude * f.k * torch.exp(-d2 / (2 * sig**2))
        return out

    def apply_inputs(self, want: dict[str, tuple[str, float]]) -> None:
        """Make the named inputs `want` ({name: (target, amplitude)}) the ones in force, among
        those set through this method: the others are switched off, and only the changed ones
        are set again (a step's inputs rarely change)."""
        for name in [n for n in self._applied if n not in want]:
            self.set_input(name, None)
            del self._applied[name]
        for name, v in want.items():
            if self._applied.get(name) != v:
                self.set_input(name, v[0], v[1])
                self._applied[name] = v

    def set_input(self, name: str, target: str | None, amplitude: float = 0.0,
                  sigma: float | None = None) -> None:
        """Named external input (switch it off with amplitude 0 or target None)."""
        if target is None or amplitude == 0:
            self.inputs.pop(name, None)
        else:
            self.inputs[name] = self.profile(target, amplitude, sigma)
        self.S_ext = sum(self.inputs.values()) if self.inputs else \
            torch.zeros(self.N, dtype=self.dtype)
        self._drive = self.h + self.S_ext

    # -- dynamics ----------------------------------------------------------------------------
    def reset(self) -> None:
        self.u = self.h0.clone()
        self.h = self.h0.clone()
        self.inputs: dict[str, torch.Tensor] = {}
        self._applied: dict[str, tuple[str, float]] = {}
        self.S_ext = torch.zeros(self.N, dtype=self.dtype)
        self.t = 0.0
        self._first = True
        # preallocated buffers and their per-bank views: a step allocates nothing
        self._f = torch.empty(self.N, dtype=self.dtype)
        self._lat = torch.empty(self.N, dtype=self.dtype)
        self._bthr = -self.beta * self.thr
        self._decay = 1 - self.rate
        self._views = []
        for b in self.banks:
            F, a = len(b.fields), b.offset
            fb = self._f[a:a + F * b.n].view(F, b.n)
            out = self._lat[a:a + F * b.n].view(F, b.n)
            self._views.append((b, fb if b.shared else fb.unsqueeze(1),
                                out if b.shared else out.unsqueeze(1)))
        self._drive = self.h + self.S_ext
        n_src = len(self.sources)
        self._g = torch.zeros(n_src, dtype=torch.bool)
        self._Sc = torch.zeros(self.N, dtype=self.dtype)

    def output(self, u: torch.Tensor, out: torch.Tensor | None = None) -> torch.Tensor:
        """f(u): the sigmoid of Erlhagen 2014 Eq 3, or Amari's step for fields with output: step."""
        f = torch.addcmul(self._bthr, u, self.beta, out=out).sigmoid_()
        if self.any_step:
            f = torch.where(self.step_out, (u > self.thr).to(u.dtype), f, out=out)
        return f

    def step(self) -> None:
        """One Euler step: u(n+1) = u(n) + dt/tau (-u(n) + h + S_ext + S_coupling + lateral),
        the lateral input from f(u(n)), the state this step starts from (`order: euler`). With
        `order: cosivina` the first step after `reset` has no lateral input, as in cosivina,
        whose interaction elements start with a zero output and are stepped after their field;
        every later step is the same."""
        u, lat = self.u, self._lat
        self.output(u, out=self._f)
        if self._first and self.cfg.order == "cosivina":
            lat.zero_()
        else:
            for b, fb, out in self._views:
                if b.shared:
                    torch.mm(fb, b.kernel, out=out)
                else:
                    torch.bmm(fb, b.kernel, out=out)
        self._first = False
        lat.add_(self._drive)
        if self.graded:
            learn = self._graded_input(lat)
        if self.sources:
            # gates change seldom: recompute the coupling input only when they do
            g = u.index_select(0, self.src_flat).view(-1, self.src_width).amax(-1) \
                > self.src_thr
            if not torch.equal(g, self._g):
                self._g = g
                self._Sc = self.Ct[g].sum(0) if bool(g.any()) else torch.zeros_like(u)
            lat.add_(self._Sc)
        u.mul_(self._decay).addcmul_(lat, self.rate)   # u + dt/tau (-u + drive + lateral)
        if self.graded:
            for W, pre, post, rate in learn:           # from the outputs this step began with
                hebbian_(W, pre, post, rate)
        if self.any_noise:
            u.addcmul_(torch.randn(self.N, generator=self.gen, dtype=self.dtype), self.noise_amp)
        if self.forget:
            for fc, s in self.forget:
                bump = bool((u[s] > fc.threshold).any())
                fg = fc.forget
                target, r = (fg.h_mono, fg.r_forget) if bump else (fc.h, fg.r_restore)
                self.h[s] += self.cfg.dt * r * (target - self.h[s])
            torch.add(self.h, self.S_ext, out=self._drive)
        self.t += self.cfg.dt

    def _graded_input(self, lat: torch.Tensor) -> list:
        """Add the projections', weights' and traces' inputs to `lat`; returns the learning
        steps (W, pre, post, rate) whose window is open at this step's start."""
        f = self._f
        for proj, src, tgt, w in self.projections:
            lat[tgt].add_(proj(f[src]), alpha=w)
        learn = []
        for key, c, src, tgt in self._weights:
            W = self.learned[key]
            lat[tgt].add_(f[src] @ W, alpha=c.weight)
            if c.learn is None:
                continue
            if c.learn.window == "target":
                open_ = self.u[tgt] > self.thr[tgt]
                if bool(open_.any()):
                    learn.append((W, f[src], f[tgt], open_.to(W.dtype) * (self.cfg.dt
                                                                          / c.learn.tau)))
            elif self._window(c.learn.window):
                learn.append((W, f[src], f[tgt], self.cfg.dt / c.learn.tau))
        if self._traces:
            lat.addcmul_(self._P, self._trace_w)
            rate = self._trace_rate
            if self._gated_traces:
                rate = rate.clone()
                for s, window, r in self._gated_traces:
                    if window == "target":             # per neuron, where it is on
                        rate[s] = (self.u[s] > self.thr[s]).to(rate.dtype) * r
                    elif self._window(window):
                        rate[s] = r
            if self._trace_learns:
                learn.append((self._P, f, f, rate))
        return learn

    def _window(self, window: str) -> bool:
        """eps(t) of Eq 2: always, never, a FIELD.pop suprathreshold, or any neuron of FIELD."""
        if window == "always":
            return True
        if window == "never":
            return False
        if "." in window:
            i = self.pop_of[window]
            return bool(self.u[self.pop_idx[i]].amax() > self.pop_thr[i])
        s = self.slices[window]
        return bool((self.u[s] > self.thr[s]).any())

    # -- learned state -----------------------------------------------------------------------
    def save_learned(self, path: str | Path) -> None:
        """The learned weights and traces as `<path>.safetensors` + `<path>.json` (the JSON,
        written last, names the tensors' file and their shapes: a kill leaves the last pair)."""
        from safetensors.torch import save

        from runio.atomic import write_bytes, write_json

        path = Path(path)
        data = save({k: v.contiguous() for k, v in self.learned.items()})
        tensors = path.with_name(f"{path.name}.safetensors")
        write_bytes(tensors, data)
        write_json(path.with_name(f"{path.name}.json"), {
            "format": "dnf-learned/1", "architecture": self.cfg.name, "safetensors":
            tensors.name, "shapes": {k: list(v.shape) for k, v in self.learned.items()},
            "t": self.t})

    def load_learned(self, path: str | Path) -> None:
        """Put a `save_learned` pair back; one ArchitectureError names every problem (a
        missing or unreadable file, another architecture, a missing, extra or misshapen
        tensor, NaN) and changes nothing."""
        import json

        from safetensors.torch import load_file

        path = Path(path)
        meta_path = path.with_name(f"{path.name}.json")
        try:
            meta = json.loads(meta_path.read_text())
            tensors = load_file(path.with_name(str(meta["safetensors"])))
        except (OSError, ValueError, KeyError, TypeError) as e:
            raise ArchitectureError(f"{meta_path}: cannot load learned weights ({e})") from None
        p = []
        if meta.get("architecture") != self.cfg.name:
            p.append(f"saved by architecture {meta.get('architecture')!r}, this is "
                     f"{self.cfg.name!r}")
        for k in sorted(set(self.learned) - set(tensors)):
            p.append(f"{k} missing")
        for k in sorted(set(tensors) - set(self.learned)):
            p.append(f"{k} is not a learned coupling of this architecture")
        for k in sorted(set(tensors) & set(self.learned)):
            if tuple(tensors[k].shape) != tuple(self.learned[k].shape):
                p.append(f"{k} has shape {list(tensors[k].shape)}, the coupling "
                         f"{list(self.learned[k].shape)}")
            elif not bool(torch.isfinite(tensors[k]).all()):
                p.append(f"{k} holds NaN or inf")
        if p:
            raise ArchitectureError(f"{meta_path}: " + "; ".join(p))
        for k, v in tensors.items():
            self.learned[k].copy_(v)

    def run(self, steps: int, record: bool = True) -> dict[str, np.ndarray]:
        """Advance `steps` Euler steps; returns {field: (steps, size)} of u (the history)."""
        hist = torch.empty(steps, self.N, dtype=self.dtype) if record else None
        for k in range(steps):
            self.step()
            if record:
                hist[k] = self.u
        if not record:
            return {}
        return {name: hist[:, s].numpy().copy() for name, s in self.slices.items()}

    # -- readings ----------------------------------------------------------------------------
    def field_u(self, name: str) -> np.ndarray:
        return self.u[self.slices[name]].numpy().copy()

    def _above(self, field: str) -> np.ndarray:
        """Each population's peak u minus its threshold (> 0: suprathreshold, the gate g_j)."""
        a, b = self.pop_range[field]
        return (self.u[self.pop_idx[a:b]].amax(-1) - self.pop_thr[a:b]).numpy()

    def active(self, field: str) -> list[str]:
        """The populations of `field` that are suprathreshold now."""
        above = self._above(field)
        pops = self.cfg.field(field).populations
        return [pops[i] for i in np.nonzero(above > 0)[0]]

    def winner(self, field: str) -> str | None:
        """The most active suprathreshold population of a decision field, or None."""
        above = self._above(field)
        if not len(above) or above.max() <= 0:
            return None
        return self.cfg.field(field).populations[int(above.argmax())]
