"""Fitting templates to an observed point cloud and ranking the grasps (paper Sec. V, Fig. 10).

``PartMatcher.match(obs)`` takes one ``ObservedCloud`` (``observation``) and
returns ``GraspCandidate``s ranked by how well a template fits there:

1. Hypotheses: at seed points spread over the cloud (farthest-point sampling,
   moved off rims), put the template's *anchor* -- the point where the
   approach axis z_G first meets the part, normal facing the palm -- on the
   seed, its normal along the seed's normal, and its tangent directions along
   the seed's (four turns about the normal). So the palm is always on the
   observed side. Each is pre-scored on tabulated distance fields
   (``scoring.prescore``); those whose gripper would sit in the observed
   surface or the table go last.
2. Refine the best with truncated symmetric ICP (``kernels.matching.refine_templates``),
   score them exactly (``scoring.score_pose``) and polish the best by small turns about
   z_G and slides toward the centroid.
3. Rank by cost plus small preferences: near the observed centroid (across
   the approach), clearance beside the open fingers, pads closing square onto
   the surface, fingers in space a camera saw, and the part held the way up
   it was demonstrated. The next best unrefined hypotheses follow, as
   alternatives for the collision filter.

Templates come from ``templates``; the gripper from ``gripper.GripperModel``.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Literal

import numpy as np

import partgrasp_drake.plan.kernels as K
from .candidates import GraspCandidate
from ..learn.descriptors import matching_descriptors
from ..learn.features import check_dissimilarity
from ..world.gripper import DEFAULT_GRIPPER, GripperModel
from .observation import ObservedCloud, surface_seeds
from ..world.schedule import SequencerConfig
from .scoring import (CoarseView, Fit, TemplateStack, fit_with_contacts, observation_args,
                      prescore_visible_all, template_bank, upright_penalty, view_array)
from .templates import Template, prepare_template

T_DEFAULT = 0.02
#: The centroid weights (here and in the geometric generators) are per this distance, 10 cm.
CENTROID_DISTANCE_UNIT = 0.1
#: Hypotheses per seed: the template's anchor frame at four quarter turns about the seed's
#: normal (a tangent direction is only defined up to its sign and the other tangent).
TURNS_PER_SEED = 4
#: Added to the pre-score of a hypothesis whose gripper would sit in the observed surface
#: or the table: more than a fit costs, so that these are refined last (an ordering, not a
#: preference to tune).
BLOCKED_PENALTY = 1.0


@dataclass
class MatchingConfig:
    """Parameters of ``PartMatcher`` (lengths in metres)."""

    T: float = T_DEFAULT
    #: The pre-score runs on the observed points averaged on this coarser grid ...
    coarse_voxel_size: float = 0.008
    #: ... against a distance field to the observed cloud with cells this size ...
    observed_grid_size: float = 0.005
    #: ... and fields to the templates with cells this size.
    grid_size: float = 0.004
    n_seeds: int = 16
    #: Templates given a full pre-score: the best this many by their template-to-cloud fit
    #: alone (all of them when the dictionary has no more). Keeps the cost per plan nearly
    #: flat in the dictionary's size.
    shortlist: int = 24
    #: Template points used to draw up the shortlist (the first of the pre-score points).
    shortlist_points: int = 24
    #: Seeds are moved toward the centre of the surface around them (see surface_seeds).
    seed_shift_radius: float = 0.025
    #: Template anchor: points within this of the nearest distance to z_G qualify ...
    anchor_axis_tolerance: float = 0.01
    #: ... and its frame is fitted to the template points within this radius.
    anchor_radius: float = 0.025
    #: Template points used for the hypothesis pre-score (all are used when refining).
    n_template_points: int = 80
    #: Template points used by ICP and the exact score.
    n_icp_points: int = 200
    #: Hypotheses refined with ICP and scored exactly, at most ``max_refine_per_template``
    #: of them from any one template (so that different parts compete).
    n_refine: int = 5
    max_refine_per_template: int = 2
    icp_iterations: int = 3
    #: ICP stops when a step moves less than this (metres, and rotation-matrix entries) ...
    icp_tolerance: float = 2e-4
    #: ... and sees observed points within the ROI's reach grown by this.
    icp_reach_margin: float = 0.03
    #: The best this many refined fits are polished: turns about z of G (degrees), then
    #: slides toward the centroid (metres), kept when they rank better.
    n_polish: int = 1
    polish_turns_deg: tuple[float, ...] = (-30.0, -15.0, 15.0, 30.0)
    polish_slides: tuple[float, ...] = (0.015, 0.03, 0.05, 0.08)
    #: Further hypotheses returned as they are (pre-scored, not refined), ranked after the
    #: refined ones by ``unrefined_penalty``: alternatives for the collision filter.
    n_alternatives: int = 20
    unrefined_penalty: float = 0.03
    #: Cost per observed point inside the solid gripper (palm, fingers) at the grasp.
    collision_weight: float = 2.0
    #: Ranking: added cost per 10 cm between G and the observed centroid, horizontally.
    centroid_weight: float = 0.05
    #: Wanted free space between the grasped surface and each open finger pad.
    clearance: float = 0.01
    clearance_weight: float = 0.1
    #: Points this close outside the pads' area still count as between them, and a
    #: surface within this of the outermost one is where a pad first touches.
    contact_tolerance: float = 0.005
    #: Ranking: added cost for the fraction of the fingers' volume that lies where no
    #: camera could see (behind the observed surface): hidden parts of the object may be
    #: there. Needs known camera poses.
    occlusion_weight: float = 0.5
    #: Ranking: added cost for pads that would not close square onto the surface,
    #: weight * (1 - mean |n . x_G|) at the first contacts (edges and corners slip).
    alignment_weight: float = 0.3
    #: Open wider than the template's width (up to the stroke) when that gives clearance.
    adapt_width: bool = True
    #: Hypotheses with more observed points inside the gripper are refined last.
    max_points_in_gripper: int = 2
    #: Ranking: added cost for tilting a template away from how it was demonstrated,
    #: weight * (1 - |cos|) of the angle between its demonstrated up and the world's up
    #: (sign-free: a part may be symmetric). Training objects are taken to rest z up.
    upright_weight: float = 0.2
    seed: int = 0
    #: Ranking by part shape: "paper" (the fit cost above) or "fpfh": after refinement, the
    #: share ``descriptor_weight`` of each candidate's fit cost in its rank key goes to the
    #: descriptor distance (``features``: FPFH and moments) between the template and the
    #: observed points in its ROI, so that a part of another size but the same shape can
    #: still rank well (``descriptors.TemplateDescriptors.rerank``).
    dissimilarity: Literal["paper", "fpfh"] = "paper"
    descriptor_weight: float = 0.5

    def validate(self, where: str = "matching") -> None:
        """Raises ValueError naming the field when a value has the wrong type or is out of
        range."""
        for name in ("T", "coarse_voxel_size", "observed_grid_size", "grid_size",
                     "anchor_radius", "clearance"):
            v = getattr(self, name)
            if not (_is_real(v) and v > 0):
                raise ValueError(f"{where}.{name}: expected a length > 0 m, got {v!r}")
        for name in ("seed_shift_radius", "anchor_axis_tolerance", "icp_tolerance",
                     "icp_reach_margin", "contact_tolerance"):
            v = getattr(self, name)
            if not (_is_real(v) and v >= 0):
                raise ValueError(f"{where}.{name}: expected a length >= 0 m, got {v!r}")
        for name in ("unrefined_penalty", "collision_weight", "centroid_weight",
                     "clearance_weight", "occlusion_weight", "alignment_weight",
                     "upright_weight"):
            v = getattr(self, name)
            if not (_is_real(v) and v >= 0):
                raise ValueError(f"{where}.{name}: expected a number >= 0, got {v!r}")
        for name in ("n_seeds", "shortlist", "shortlist_points", "n_template_points",
                     "n_icp_points", "max_refine_per_template"):
            v = getattr(self, name)
            if not (_is_integer(v) and v >= 1):
                raise ValueError(f"{where}.{name}: expected an integer >= 1, got {v!r}")
        for name in ("n_refine", "icp_iterations", "n_polish", "n_alternatives",
                     "max_points_in_gripper", "seed"):
            v = getattr(self, name)
            if not (_is_integer(v) and v >= 0):
                raise ValueError(f"{where}.{name}: expected an integer >= 0, got {v!r}")
        if not isinstance(self.adapt_width, bool):
            raise ValueError(f"{where}.adapt_width: expected true or false, got "
                             f"{self.adapt_width!r}")
        turns = self.polish_turns_deg
        if not (isinstance(turns, (tuple, list))
                and all(_is_real(v) and -180 <= v <= 180 for v in turns)):
            raise ValueError(f"{where}.polish_turns_deg: expected a list of angles in "
                             f"[-180, 180] degrees, got {turns!r}")
        slides = self.polish_slides
        if not (isinstance(slides, (tuple, list)) and all(_is_real(v) and v > 0 for v in slides)
                and all(a < b for a, b in zip(slides, slides[1:]))):
            raise ValueError(f"{where}.polish_slides: expected a list of increasing lengths "
                             f"> 0 m, got {slides!r}")
        check_dissimilarity(self.dissimilarity, f"{where}.dissimilarity")
        w = self.descriptor_weight
        if not (_is_real(w) and 0 <= w <= 1):
            raise ValueError(f"{where}.descriptor_weight: expected a number in [0, 1], "
                             f"got {w!r}")


def _is_real(v) -> bool:
    """A finite number, not a bool."""
    return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)


def _is_integer(v) -> bool:
    return isinstance(v, numbers.Integral) and not isinstance(v, bool)


def _rot_z(a: float) -> np.ndarray:
    return np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1.0]])


class PartMatcher:
    """Fits templates to observed clouds. Build once per dictionary, call ``match`` per view.

    ``gripper`` is the hand whose grasps are ranked; ``pregrasp_distance`` how far back
    along -z of G the executor starts its approach (``SequencerConfig``).
    """

    def __init__(self, templates: list[Template], config: MatchingConfig | None = None,
                 gripper: GripperModel = DEFAULT_GRIPPER,
                 pregrasp_distance: float = SequencerConfig.pregrasp_distance,
                 method: str = "part"):
        if not templates:
            raise ValueError("no templates to match (empty dictionary?)")
        self.config = config or MatchingConfig()
        self.gripper, self.pregrasp_distance, self.method = gripper, pregrasp_distance, method
        rng = np.random.default_rng(self.config.seed)
        self._templates = [prepare_template(t, self.config, rng) for t in templates]
        self._template_index = {p.template.index: i for i, p in enumerate(self._templates)}
        # For the batched shortlist: a few points per template tell which cannot fit.
        self._stack = TemplateStack.of(self._templates, self.config.shortlist_points)
        # With dissimilarity "fpfh": the templates' descriptors, once per matcher (else None).
        self._descriptors = matching_descriptors(self._templates, self.config)
        self._max_reach = max(p.reach for p in self._templates)
        # Every template's arrays for the kernels that score many at once.
        self._bank = template_bank(self._templates, self.config, gripper)

    @property
    def templates(self) -> list[Template]:
        return [p.template for p in self._templates]

    @staticmethod
    def _seed_frames(obs: ObservedCloud, seeds) -> np.ndarray:
        """(4S, 3, 3): at each seed its normal and tangents, at four turns about the normal."""
        n, tng = obs.local_frames(seeds)
        tng = tng - np.einsum("ij,ij->i", tng, n)[:, None] * n
        tng /= np.linalg.norm(tng, axis=1, keepdims=True)
        Fs = np.stack([tng, np.cross(n, tng), n], axis=2)            # (S, 3, 3)
        return np.concatenate([Fs @ _rot_z(a) for a in np.arange(TURNS_PER_SEED) * np.pi / 2])

    @staticmethod
    def _hypotheses(frames, seed_points, pt):
        """Rotations (H, 3, 3) and translations (H, 3) putting the anchor on each seed."""
        Rs = frames @ pt.anchor_frame.T
        return Rs, np.tile(seed_points, (TURNS_PER_SEED, 1)) - Rs @ pt.anchor

    def _shortlist(self, view, frames, seed_points, views) -> list[int]:
        """The templates worth a full pre-score: ranked by their best hypothesis on the
        template-to-cloud term alone (a table lookup per template point), the best
        ``shortlist`` of them (all when there are that few)."""
        cfg = self.config
        if len(self._templates) <= cfg.shortlist:
            return list(range(len(self._templates)))
        best = prescore_visible_all(self._stack, view, frames, seed_points, cfg, views).min(axis=1)
        return sorted(np.argsort(best, kind="stable")[:cfg.shortlist].tolist())

    def match(self, obs: ObservedCloud) -> list[GraspCandidate]:
        """Ranked grasp candidates on an observation (``observation.observe``)."""
        cfg = self.config
        seeds = surface_seeds(obs, cfg.n_seeds, cfg.seed_shift_radius, cfg.seed)
        view = CoarseView(obs, cfg)
        frames, seed_points = self._seed_frames(obs, seeds), obs.points[seeds]
        # Every hypothesis puts the anchor on its seed: a template's ROI lies within its
        # reach of the seed. The neighbourhoods of the widest reach, nearest first.
        near = view.sorted_neighbourhoods(seed_points, self._max_reach)
        tis = self._shortlist(view, frames, seed_points, obs.view_points)
        H = len(frames)
        Rs, ts, up = np.empty((len(tis), H, 3, 3)), np.empty((len(tis), H, 3)), np.empty(
            (len(tis), H))
        for k, ti in enumerate(tis):
            pt = self._templates[ti]
            Rs[k], ts[k] = self._hypotheses(frames, seed_points, pt)
            up[k] = upright_penalty(pt.template, Rs[k], cfg)
        # The pre-score of every hypothesis; each template's best few, and whether their
        # gripper would sit in the observed surface or in the table (not worth refining:
        # the filter would reject them; they stay as a last resort).
        costs, order, free = K.prescore_templates(
            self._bank, np.asarray(tis, np.int64), Rs.astype(np.float32),
            ts.astype(np.float32), Rs, ts, up, view.points32, near.idx, near.dist,
            view_array(obs), *view.grid.kernel_args(), float(view.weight),
            float(cfg.collision_weight), max(cfg.n_refine, cfg.n_alternatives),
            np.ascontiguousarray(view.points, float), int(cfg.max_points_in_gripper),
            obs.table_z is not None, float(obs.table_z or 0.0), float(self.pregrasp_distance))
        # (cost, template, hypothesis) in template order, sorted (stably) by cost.
        key = np.take_along_axis(costs, order, axis=1) + np.where(free, 0.0, BLOCKED_PENALTY)
        which = np.argsort(key.ravel(), kind="stable")
        ks, js = np.divmod(which, order.shape[1])
        scored = list(zip(key.ravel()[which].tolist(), ks.tolist(), order[ks, js].tolist()))
        chosen, rest, per = [], [], {}
        for item in scored:
            ti = tis[item[1]]
            if len(chosen) < cfg.n_refine and per.get(ti, 0) < cfg.max_refine_per_template:
                per[ti] = per.get(ti, 0) + 1
                chosen.append(item)
            elif len(rest) < cfg.n_alternatives:
                rest.append(item)
            if len(chosen) == cfg.n_refine and len(rest) == cfg.n_alternatives:
                break
        out = []
        if chosen:
            c_tis = [tis[k] for _, k, _ in chosen]
            R0 = np.array([Rs[k, h] for _, k, h in chosen])
            t0 = np.array([ts[k, h] for _, k, h in chosen])
            out = self._candidates(obs, c_tis, *self._refine(obs, c_tis, R0, t0))
        out.sort(key=lambda c: c.rank_key)
        out = [self._polish(obs, c) if i < cfg.n_polish else c for i, c in enumerate(out)]
        # Behind the refined fits, the next best hypotheses as they are: alternatives for
        # when the filter rejects the best ones (a finger would hit the pot beside a handle).
        out += [self._candidate(obs, tis[k], Rs[k, h], ts[k, h], prescored=cost)
                for cost, k, h in rest]
        if self._descriptors is not None:
            out = self._descriptors.rerank(obs, out, cfg.descriptor_weight)
        out.sort(key=lambda c: c.rank_key)
        return out

    def _refine(self, obs, tis, Rs, ts):
        """``refine_icp`` of templates tis from poses (Rs, ts), in one compiled call."""
        cfg = self.config
        T = float(cfg.T)
        _, views, grid, _ = observation_args(obs, T)
        return K.refine_templates(self._bank, np.asarray(tis, np.int64),
                                  np.ascontiguousarray(Rs, float), np.ascontiguousarray(ts, float),
                                  views, *grid, T, int(cfg.icp_iterations),
                                  float(cfg.icp_tolerance))

    def _polish(self, obs, cand: GraspCandidate) -> GraspCandidate:
        """Local search on the ranking key around a refined fit.

        ICP aligns a part but cannot tell where along a symmetric part (a handle,
        a long body) to grasp, nor fix a rotation about the approach axis that the
        tolerant T hides; the preferences can. Try small turns about z of G, then
        slides toward the centroid (across the approach), keeping what ranks better.
        """
        ti = self._template_index[cand.prototype]
        best = cand
        R0, t0 = cand.X_WG[:3, :3], cand.X_WG[:3, 3]
        turns = [R0 @ _rot_z(np.radians(deg)) for deg in self.config.polish_turns_deg]
        for c in self._candidates(obs, [ti] * len(turns), turns, [t0] * len(turns)):
            if c.rank_key < best.rank_key:
                best = c
        R, t = best.X_WG[:3, :3], best.X_WG[:3, 3]
        off = obs.centroid - t
        off -= np.dot(off, R[:, 2]) * R[:, 2]
        dist = np.linalg.norm(off)
        slides = []
        for step in self.config.polish_slides:
            if step >= dist:
                break
            slides.append(t + off / dist * step)
        for c in self._candidates(obs, [ti] * len(slides), [R] * len(slides), slides):
            if c.rank_key < best.rank_key:
                best = c
        return best

    def _candidates(self, obs, tis, Rs, ts) -> list[GraspCandidate]:
        """``_candidate`` of each (template, pose), the fits in one compiled call."""
        if not len(tis):
            return []
        cfg, g = self.config, self.gripper
        T = float(cfg.T)
        points, views, grid, memo = observation_args(obs, T)
        Rs, ts = np.ascontiguousarray(Rs, float), np.ascontiguousarray(ts, float)
        # grasp_contacts, then score_pose at the width it opens to, in one pass each.
        fits = K.fit_templates(self._bank, np.asarray(tis, np.int64), Rs, ts, points, views,
                               *grid, T, float(cfg.collision_weight), float(cfg.clearance),
                               float(cfg.contact_tolerance), bool(cfg.adapt_width), -1.0, *memo)
        return [self._candidate(obs, ti, R, t, fit=(Fit(float(f), int(no), int(round(nv))),
                                                    float(cl), float(w), float(al)))
                for ti, R, t, f, no, nv, cl, w, al in zip(tis, Rs, ts, *fits)]

    def _candidate(self, obs, ti, R, t, prescored=None, fit=None) -> GraspCandidate:
        cfg, pt, g = self.config, self._templates[ti], self.gripper
        # Offset from the centroid, not counting the part along the approach axis: a
        # top grasp sits above the centroid, a side grasp in front of it.
        off = obs.centroid - t
        dist = float(np.linalg.norm(off - np.dot(off, R[:, 2]) * R[:, 2]))
        X = np.eye(4)
        X[:3, :3], X[:3, 3] = R, t
        if prescored is not None:
            # An unrefined fallback (its pre-score holds the upright term already), ranked
            # after refined fits of the same cost; contacts and visibility are left to the
            # filter.
            key = (prescored + cfg.unrefined_penalty
                   + cfg.centroid_weight * dist / CENTROID_DISTANCE_UNIT)
            return GraspCandidate(X, g.clip_width(pt.template.width), pt.template.index,
                                  float(prescored), float(key), distance_to_centroid=dist,
                                  method=self.method)
        up = float(upright_penalty(pt.template, R[None], cfg)[0])
        # grasp_contacts, then score_pose at the width it opens to (given, or here).
        fit, clearance, width, alignment = fit or fit_with_contacts(pt, obs, R, t, cfg, g)
        deficit = max(0.0, cfg.clearance - clearance) / cfg.clearance
        # Fingers in space no camera saw may meet hidden parts of the object there.
        hidden = obs.hidden_fraction(g.finger_samples(width), R, t) if obs.buffers else 0.0
        key = (fit.cost + cfg.centroid_weight * dist / CENTROID_DISTANCE_UNIT
               + cfg.clearance_weight * deficit
               + cfg.occlusion_weight * hidden + cfg.alignment_weight * (1.0 - alignment) + up)
        return GraspCandidate(X, float(width), pt.template.index, fit.cost, float(key),
                              fit.n_obs, fit.n_vis, float(clearance), dist, self.method)
