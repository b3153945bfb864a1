// biped7-cli animate: the page script. BIPED7_GAIT (inlined by the CLI) holds the gait CSV's
// columns decimated to `rate` Hz and the robot's geometry from the URDF; THREE is the vendored
// three.js. The page draws each frame twice: a 2D sagittal stick view over the terrain with the
// ZMP and the support polygon, and a 3D view with the links as solids.
// URL fragment: #t=SECONDS shows that instant paused (for links and tests), &speed=S.
"use strict";
(function () {
  const G = BIPED7_GAIT;
  const n = G.t.length;
  const sides = ["left", "right"];

  // A pitch θ about +y maps local (x, z) to (x cos θ + z sin θ, −x sin θ + z cos θ)
  // (docs/conventions.md: a positive angle turns a link's z axis forward).
  const rot = (th, p) => [p[0] * Math.cos(th) + p[1] * Math.sin(th), -p[0] * Math.sin(th) + p[1] * Math.cos(th)];
  const add = (a, b) => [a[0] + b[0], a[1] + b[1]];

  // World points and absolute link angles at sample k.
  function pose(k) {
    const pitch = G.base_pitch[k], base = [G.base_x[k], G.base_z[k]];
    const P = { base, pitch, torsoTop: add(base, rot(pitch, [0, G.model.torso_length])) };
    for (const s of sides) {
      const leg = G.model.legs[s];
      const hip = add(base, rot(pitch, leg.hip));
      const thigh = pitch + G["q_" + s + "_hip"][k];
      const knee = add(hip, rot(thigh, leg.knee));
      const shank = thigh + G["q_" + s + "_knee"][k];
      const ankle = add(knee, rot(shank, leg.ankle));
      const foot = shank + G["q_" + s + "_ankle"][k];
      P[s] = { hip, knee, ankle, thigh, shank, foot,
               heel: add(ankle, rot(foot, leg.heel)), toe: add(ankle, rot(foot, leg.toe)) };
    }
    return P;
  }

  // The CSV has no terrain: rebuild it as tools/plot/plot_gait.py does. Feet known to be flat
  // (both at the first and last sample, where the walk stands still; the stance foot in the
  // middle of each single support) give pieces of ground; pieces are joined where their lines
  // meet (a change of slope) or by a riser half-way between them (stairs).
  function terrain() {
    const pieces = [];
    const flat = (s, k) => { const P = pose(k); pieces.push([P[s].heel, P[s].toe]); };
    for (const k of [0, n - 1]) for (const s of sides) flat(s, k);
    for (let k = 0; k < n;) {
      if (G.phase[k] !== "s") { k++; continue; }
      const start = k;
      while (k < n && G.phase[k] === "s" && G.support[k] === G.support[start] && G.step[k] === G.step[start]) k++;
      flat(G.support[start] === "l" ? "left" : "right", Math.floor((start + k - 1) / 2));
    }
    pieces.sort((a, b) => a[0][0] - b[0][0]);
    const unique = pieces.filter((p, i) => i === 0 ||
      Math.abs(p[0][0] - pieces[i - 1][0][0]) >= 0.01 || Math.abs(p[0][1] - pieces[i - 1][0][1]) >= 0.01);
    const dir = (p) => { const dx = p[1][0] - p[0][0], dz = p[1][1] - p[0][1], L = Math.hypot(dx, dz); return [dx / L, dz / L]; };
    const first = unique[0], last = unique[unique.length - 1], m = 0.6;
    const u0 = dir(first), u1 = dir(last);
    const line = [[first[0][0] - m * u0[0], first[0][1] - m * u0[1]], first[0]];
    for (let i = 0; i + 1 < unique.length; i++) {
      const a1 = unique[i][1], b0 = unique[i + 1][0], ua = dir(unique[i]), ub = dir(unique[i + 1]);
      const cross = ua[0] * ub[1] - ua[1] * ub[0];
      line.push(a1);
      if (b0[0] > a1[0]) {
        if (Math.abs(cross) < 1e-3) {
          const offset = ua[0] * (b0[1] - a1[1]) - ua[1] * (b0[0] - a1[0]);
          if (Math.abs(offset) > 0.002 && Math.abs(ua[1]) < 1e-3) {
            const mid = 0.5 * (a1[0] + b0[0]);
            line.push([mid, a1[1]], [mid, b0[1]]);
          }
        } else {
          const s = ((b0[0] - a1[0]) * ub[1] - (b0[1] - a1[1]) * ub[0]) / cross;
          const p = [a1[0] + s * ua[0], a1[1] + s * ua[1]];
          if (a1[0] < p[0] && p[0] < b0[0]) line.push(p);
        }
      }
      line.push(b0);
    }
    line.push(last[1], [last[1][0] + m * u1[0], last[1][1] + m * u1[1]]);
    return line;
  }
  const ground = terrain();
  function groundZ(x) {
    for (let i = 0; i + 1 < ground.length; i++) {
      const a = ground[i], b = ground[i + 1];
      if (x >= a[0] && x <= b[0] && b[0] > a[0]) return a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]);
    }
    return x < ground[0][0] ? ground[0][1] : ground[ground.length - 1][1];
  }
  // Support polygon along the ground: heel and toe points, of the loaded feet, on the ground.
  function support(k, P) {
    let lo = Infinity, hi = -Infinity;
    for (const s of sides) {
      if (!(G["grf_" + s + "_z"][k] > 1)) continue;
      let pts = [P[s].heel, P[s].toe].filter((p) => Math.abs(p[1] - groundZ(p[0])) < 0.005);
      if (pts.length === 0) pts = [P[s].heel[1] <= P[s].toe[1] ? P[s].heel : P[s].toe];
      for (const p of pts) { lo = Math.min(lo, p[0]); hi = Math.max(hi, p[0]); }
    }
    return lo <= hi ? [lo, hi] : null;
  }

  // ------------------------------------------------------------------ 2D view
  const c2 = document.getElementById("view2d"), g2 = c2.getContext("2d");
  const colors = { left: "#1f77b4", right: "#d62728" };
  function draw2d(k, P) {
    const W = c2.width, H = c2.height, span = 2.4, scale = W / span;
    const cx = P.base[0], cz = P.base[1] - 0.25;
    const X = (x) => (x - cx) * scale + W / 2, Z = (z) => H / 2 - (z - cz) * scale;
    g2.fillStyle = "#fff"; g2.fillRect(0, 0, W, H);
    g2.strokeStyle = "#eee"; g2.lineWidth = 1;
    for (let x = Math.floor(cx - span); x <= cx + span; x += 0.5) { g2.beginPath(); g2.moveTo(X(x), 0); g2.lineTo(X(x), H); g2.stroke(); }
    g2.beginPath(); g2.moveTo(X(ground[0][0]), H);
    for (const p of ground) g2.lineTo(X(p[0]), Z(p[1]));
    g2.lineTo(X(ground[ground.length - 1][0]), H); g2.closePath();
    g2.fillStyle = "#d9d9d9"; g2.fill(); g2.strokeStyle = "#666"; g2.lineWidth = 2; g2.stroke();
    const sp = support(k, P);
    if (sp) {
      g2.strokeStyle = "#2ca02c"; g2.lineWidth = 8; g2.beginPath();
      for (let i = 0; i <= 20; i++) { const x = sp[0] + (sp[1] - sp[0]) * i / 20; (i ? g2.lineTo : g2.moveTo).call(g2, X(x), Z(groundZ(x)) + 4); }
      g2.stroke();
    }
    const seg = (pts, color, width) => { g2.strokeStyle = color; g2.lineWidth = width; g2.lineJoin = "round"; g2.beginPath(); pts.forEach((p, i) => (i ? g2.lineTo : g2.moveTo).call(g2, X(p[0]), Z(p[1]))); g2.stroke(); };
    for (const s of ["right", "left"]) {  // the left leg is nearer the viewer looking from the left
      const L = P[s];
      seg([L.hip, L.knee, L.ankle], colors[s], 6);
      seg([L.ankle, L.heel, L.toe, L.ankle], colors[s], 4);
    }
    seg([P.base, P.torsoTop], "#333", 10);
    g2.fillStyle = "#ff7f0e"; g2.beginPath(); g2.arc(X(G.zmp_x[k]), Z(G.zmp_z[k]), 7, 0, 2 * Math.PI); g2.fill();
    g2.fillStyle = "#333"; g2.font = "22px sans-serif";
    g2.fillText("x = " + P.base[0].toFixed(2) + " m", 16, H - 16);
  }

  // ------------------------------------------------------------------ 3D view
  // World (x forward, y left, z up) to three.js (x right, y up, z to the viewer): (x, z, −y).
  let draw3d = () => {};
  const c3 = document.getElementById("view3d");
  const hasWebGL = (() => { try { const c = document.createElement("canvas"); return !!(c.getContext("webgl2") || c.getContext("webgl")); } catch (e) { return false; } })();
  if (hasWebGL) {
    const renderer = new THREE.WebGLRenderer({ canvas: c3, antialias: true, preserveDrawingBuffer: true });
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xf0f3f7);
    const camera = new THREE.PerspectiveCamera(40, c3.width / c3.height, 0.05, 100);
    scene.add(new THREE.AmbientLight(0xffffff, 0.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6); sun.position.set(2, 4, 3); scene.add(sun);
    const mat = (c) => new THREE.MeshStandardMaterial({ color: c, roughness: 0.6 });
    {  // the terrain: the ground profile, closed below, extruded 1 m across (y)
      const floor = Math.min(...ground.map((p) => p[1])) - 0.2;
      const shape = new THREE.Shape();
      shape.moveTo(ground[0][0], floor);
      for (const p of ground) shape.lineTo(p[0], p[1]);
      shape.lineTo(ground[ground.length - 1][0], floor);
      shape.closePath();
      const solid = new THREE.Mesh(new THREE.ExtrudeGeometry(shape, { depth: 1.0, bevelEnabled: false }), mat(0xbdbdbd));
      solid.position.z = -0.5;
      scene.add(solid);
    }
    const halfWidth = 0.1;  // legs drawn apart in y (the planar model puts both at y = 0)
    const limb = (radius, color) => { const m = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 1, 20), mat(color)); scene.add(m); return m; };
    const torso = new THREE.Mesh(new THREE.BoxGeometry(0.16, 1, 2 * halfWidth + 0.12), mat(0x555555)); scene.add(torso);
    const parts = {};
    for (const s of sides) {
      const color = s === "left" ? 0x1f77b4 : 0xd62728;
      parts[s] = { thigh: limb(0.04, color), shank: limb(0.03, color),
                   foot: (() => { const m = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 0.08), mat(color)); scene.add(m); return m; })(),
                   y: s === "left" ? halfWidth : -halfWidth };
    }
    const zmp = new THREE.Mesh(new THREE.SphereGeometry(0.025, 16, 12), mat(0xff7f0e)); scene.add(zmp);
    const place = (m, a, b, angle, y) => {  // a link from a to b (world x, z), turned by angle
      m.position.set((a[0] + b[0]) / 2, (a[1] + b[1]) / 2, -y);
      m.rotation.z = -angle;
      m.scale.y = Math.hypot(b[0] - a[0], b[1] - a[1]);
    };
    draw3d = (k, P) => {
      place(torso, P.base, P.torsoTop, P.pitch, 0);
      for (const s of sides) {
        const L = P[s], p = parts[s];
        place(p.thigh, L.hip, L.knee, L.thigh, p.y);
        place(p.shank, L.knee, L.ankle, L.shank, p.y);
        const leg = G.model.legs[s];
        const centre = add(L.ankle, rot(L.foot, [(leg.heel[0] + leg.toe[0]) / 2, leg.heel[1] / 2]));
        p.foot.position.set(centre[0], centre[1], -p.y);
        p.foot.rotation.z = -L.foot;
        p.foot.scale.set(leg.toe[0] - leg.heel[0], -leg.heel[1], 1);
      }
      zmp.position.set(G.zmp_x[k], G.zmp_z[k] + 0.01, 0);
      camera.position.set(P.base[0] + 1.1, P.base[1] + 0.5, 2.0);
      camera.lookAt(new THREE.Vector3(P.base[0], P.base[1] - 0.2, 0));
      renderer.render(scene, camera);
    };
  } else {
    document.getElementById("no3d").style.display = "block";
  }

  // ------------------------------------------------------------------ playback
  const slider = document.getElementById("slider"), playButton = document.getElementById("play");
  const speedSelect = document.getElementById("speed"), timeLabel = document.getElementById("time");
  const status = document.getElementById("status");
  slider.max = String(n - 1);
  let frame = 0, playing = true, clock = G.t[0], last = null;
  const frameAt = (t) => { let lo = 0, hi = n - 1; while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (G.t[mid] <= t) lo = mid; else hi = mid - 1; } return lo; };
  function show(k) {
    frame = k;
    const P = pose(k);
    draw2d(k, P);
    draw3d(k, P);
    slider.value = String(k);
    const phase = G.phase[k] === "s" ? "single support on " + (G.support[k] === "l" ? "left" : "right") : "double support";
    timeLabel.textContent = "t = " + G.t[k].toFixed(2) + " s of " + G.t[n - 1].toFixed(2) + " s, step " + G.step[k] + ", " + phase;
    status.dataset.frame = String(k);
    status.dataset.errors = String(window.biped7Errors.length);
  }
  function setPlaying(on) { playing = on; playButton.textContent = on ? "Pause" : "Play"; last = null; }
  playButton.addEventListener("click", () => setPlaying(!playing));
  slider.addEventListener("input", () => { setPlaying(false); clock = G.t[+slider.value]; show(+slider.value); });
  function tick(now) {
    if (playing) {
      if (last !== null) {
        clock += (now - last) / 1000 * parseFloat(speedSelect.value);
        if (clock > G.t[n - 1]) clock = G.t[0];
      }
      last = now;
      const k = frameAt(clock);
      if (k !== frame) show(k);
    }
    requestAnimationFrame(tick);
  }
  const params = new URLSearchParams(location.hash.slice(1));
  if (params.has("speed")) speedSelect.value = params.get("speed");
  if (params.has("t")) { clock = parseFloat(params.get("t")) || 0; setPlaying(false); }
  show(frameAt(clock));
  status.dataset.webgl = hasWebGL ? "1" : "0";
  status.dataset.ready = "1";
  requestAnimationFrame(tick);
})();
