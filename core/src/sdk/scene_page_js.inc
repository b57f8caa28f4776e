// The replay page's style, markup and code (scene_page.cpp puts the data and three.js in).
// Included once, by scene_page.cpp.

const char* kStyle = R"css(
body { font-family: sans-serif; font-size: 14px; margin: 12px; color: #222; background: #fff; }
h1 { font-size: 18px; margin: 0 0 4px 0; }
#notes { font-size: 12px; color: #555; white-space: pre-line; margin-bottom: 6px; }
#view { width: 100%; height: 62vh; min-height: 320px; border: 1px solid #ccc; position: relative; }
#view canvas { display: block; }
#controls { display: flex; align-items: center; gap: 10px; margin-top: 8px; }
#play { font-size: 14px; width: 72px; }
#track { flex: 1; }
#scrub { width: 100%; margin: 0; }
#clock { font-family: monospace; font-size: 13px; min-width: 150px; text-align: right; }
/* The range input's thumb centre travels from half a thumb (8 px) in to half a thumb short of its ends:
   the timeline spans the same, so a segment lies under the times it covers. */
#timeline { position: relative; height: 24px; margin: 2px 8px 0 8px; background: #eee; }
#timeline .seg { position: absolute; top: 0; height: 24px; overflow: hidden; white-space: nowrap; font-size: 11px;
                 line-height: 24px; color: #fff; text-shadow: 0 0 2px #000; box-sizing: border-box;
                 border-right: 1px solid #fff; padding-left: 3px; cursor: pointer; }
#cursor { position: absolute; top: -2px; width: 2px; height: 28px; background: #000; pointer-events: none; }
#legend { display: flex; flex-wrap: wrap; gap: 28px; margin-top: 10px; font-size: 12px; align-items: flex-start; }
#ramp { width: 220px; height: 12px; margin: 3px 0;
        background: linear-gradient(to right, rgb(68,1,84), rgb(59,82,139), rgb(33,145,140), rgb(94,201,98), rgb(253,231,37)); }
#ramp-ticks { width: 220px; display: flex; justify-content: space-between; }
.key { display: inline-block; width: 12px; height: 12px; margin-right: 4px; vertical-align: middle; border: 1px solid #888; }
#help { font-size: 12px; color: #555; }
)css";

const char* kBody = R"html(
<h1 id="title"></h1>
<div id="notes"></div>
<div id="view"></div>
<div id="controls">
  <button id="play" type="button">Play</button>
  <div id="track"><input id="scrub" type="range" min="0" max="1" step="any" value="0" aria-label="time">
    <div id="timeline"><div id="cursor"></div></div></div>
  <span id="clock"></span>
</div>
<div id="legend">
  <div id="values"><div id="value-label"></div><div id="ramp"></div><div id="ramp-ticks"></div></div>
  <div id="arrow-legend"></div>
  <div id="keys"></div>
  <div id="help">Drag: orbit. Wheel: zoom. Right drag: pan. Space: play/pause.<br>Open as page.html#t=2.5 for a time.</div>
</div>
)html";

const char* kScript = R"js(
(function () {
  'use strict';
  var S = JSON.parse(document.getElementById('scene').textContent);
  var $ = function (id) { return document.getElementById(id); };
  var T = S.time, N = T.length, t0 = T[0], t1 = T[N - 1], span = Math.max(t1 - t0, 1e-9);
  document.title = S.title;
  $('title').textContent = S.title;
  $('notes').textContent = S.notes.join('\n');

  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({antialias: true});
  } catch (e) {
    $('view').textContent = 'This page needs WebGL, which this browser does not offer: ' + e.message;
    console.error('replay page: no WebGL: ' + e.message);
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  $('view').appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf7f7f7);
  var camera = new THREE.PerspectiveCamera(40, 1, 0.001, 100);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  var sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(1, -1.5, 2);
  scene.add(sun);
  var fill = new THREE.DirectionalLight(0xffffff, 0.25);
  fill.position.set(-1, 1, -0.5);
  scene.add(fill);

  // Dark blue (0) through green to yellow (the top of the scale), as the SVG plots' ramp.
  var stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function ramp(t, out, k) {
    t = Math.min(1, Math.max(0, t)) * 4;
    var i = Math.min(3, Math.floor(t)), f = t - i;
    for (var c = 0; c < 3; c++) out[k + c] = (stops[i][c] + f * (stops[i + 1][c] - stops[i][c])) / 255;
  }

  var meshes = S.meshes.map(function (m) {
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices, 3));
    g.setIndex(m.faces);
    g.computeVertexNormals();
    g.computeBoundingSphere();
    var nv = m.vertices.length / 3;
    if (m.values) g.setAttribute('color', new THREE.Float32BufferAttribute(new Float32Array(3 * nv), 3));
    var material = new THREE.MeshLambertMaterial({
      color: m.values ? 0xffffff : new THREE.Color(m.colour), vertexColors: m.values ? THREE.VertexColors : THREE.NoColors,
      transparent: m.opacity < 1, opacity: m.opacity, side: THREE.DoubleSide, depthWrite: m.opacity >= 1});
    var mesh = new THREE.Mesh(g, material);
    scene.add(mesh);
    return {data: m, mesh: mesh, nv: nv};
  });
  var arrowSets = S.arrows.map(function (a) {
    var list = [];
    for (var i = 0; i < a.count; i++) {
      var h = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.01, new THREE.Color(a.colour).getHex());
      h.visible = false;
      // Forces act where bodies touch: drawn over them, or they would hide inside.
      h.line.material.depthTest = false;
      h.cone.material.depthTest = false;
      h.renderOrder = 1;
      scene.add(h);
      list.push(h);
    }
    return {data: a, list: list};
  });

  // Vertex values come one character each, the base64 alphabet's 64 levels.
  var level = {}, alphabet = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/';
  for (var c = 0; c < 64; c++) level[alphabet.charCodeAt(c)] = c;
  var direction = new THREE.Vector3();
  function show(f) {
    meshes.forEach(function (m) {
      var p = m.data.poses, k = p.length === 7 ? 0 : 7 * f;
      m.mesh.position.set(p[k], p[k + 1], p[k + 2]);
      m.mesh.quaternion.set(p[k + 4], p[k + 5], p[k + 6], p[k + 3]);
      if (m.data.values) {
        var colour = m.mesh.geometry.attributes.color, base = f * m.nv;
        for (var v = 0; v < m.nv; v++) ramp(level[m.data.values.charCodeAt(base + v)] / 63, colour.array, 3 * v);
        colour.needsUpdate = true;
      }
    });
    arrowSets.forEach(function (s) {
      var o = s.data.origins, d = s.data.vectors, n = s.data.count;
      for (var i = 0; i < n; i++) {
        var k = 3 * (f * n + i), h = s.list[i];
        direction.set(d[k], d[k + 1], d[k + 2]);
        var length = direction.length() * S.arrow.scale;
        h.visible = length > 1e-4;
        if (!h.visible) continue;
        h.position.set(o[k], o[k + 1], o[k + 2]);
        h.setDirection(direction.normalize());
        h.setLength(length, Math.min(0.3 * length, 0.015), Math.min(0.15 * length, 0.008));
      }
    });
  }

  // Frame the bodies in focus (all, when none is named) over the whole replay.
  var box = new THREE.Box3(), point = new THREE.Vector3();
  meshes.forEach(function (m) {
    if (S.focus.length && S.focus.indexOf(m.data.name) < 0) return;
    var p = m.data.poses, r = m.mesh.geometry.boundingSphere.radius;
    for (var k = 0; k < p.length; k += 7) {
      point.set(p[k], p[k + 1], p[k + 2]);
      box.expandByPoint(point.clone().addScalar(r));
      box.expandByPoint(point.clone().addScalar(-r));
    }
  });
  if (box.isEmpty()) box.set(new THREE.Vector3(-0.1, -0.1, -0.1), new THREE.Vector3(0.1, 0.1, 0.1));
  var centre = box.getCenter(new THREE.Vector3()), radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 0.01);
  if (S.focus.length) radius *= 1.5;  // room for what acts on them
  camera.position.copy(centre).add(new THREE.Vector3(1.0, -1.3, 0.8).normalize().multiplyScalar(radius / Math.sin(Math.PI / 9) * 0.9));
  camera.near = radius / 100;
  camera.far = radius * 100;
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();

  function render() { renderer.render(scene, camera); }
  controls.addEventListener('change', render);
  function resize() {
    var w = $('view').clientWidth, h = $('view').clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  }
  window.addEventListener('resize', resize);

  // Timeline: the segments under the scrubber, coloured and labelled.
  S.segments.forEach(function (g) {
    var div = document.createElement('div');
    div.className = 'seg';
    div.style.left = (100 * (g.begin - t0) / span) + '%';
    div.style.width = (100 * (Math.min(g.end, t1) - g.begin) / span) + '%';
    div.style.background = g.colour;
    div.textContent = g.label;
    div.title = g.label + ': ' + g.begin.toFixed(2) + ' - ' + g.end.toFixed(2) + ' s';
    div.addEventListener('click', function () { pause(); seek(g.begin); });
    $('timeline').insertBefore(div, $('cursor'));
  });

  // Legend.
  var anyValues = S.meshes.some(function (m) { return !!m.values; });
  if (anyValues) {
    $('value-label').textContent = S.value.label + ' (' + S.value.unit + ')';
    [0, 0.5, 1].forEach(function (q) {
      var span = document.createElement('span');
      span.textContent = (q * S.value.max).toPrecision(3) + ' ' + S.value.unit;
      $('ramp-ticks').appendChild(span);
    });
  } else {
    $('values').style.display = 'none';
  }
  if (S.arrows.length)
    $('arrow-legend').textContent = 'Arrows: 1 cm = ' + (0.01 / S.arrow.scale).toPrecision(3) + ' ' + S.arrow.unit;
  function key(colour, name) {
    var row = document.createElement('div'), swatch = document.createElement('span');
    swatch.className = 'key';
    swatch.style.background = colour;
    row.appendChild(swatch);
    row.appendChild(document.createTextNode(name));
    $('keys').appendChild(row);
  }
  var named = {};  // a body drawn as several meshes (a hand's phalanges) has one key
  S.meshes.forEach(function (m) {
    if (named[m.name]) return;
    named[m.name] = true;
    key(m.values ? 'linear-gradient(to right, rgb(68,1,84), rgb(253,231,37))' : m.colour, m.name);
  });
  S.arrows.forEach(function (a) { key(a.colour, a.name + ' (arrows)'); });

  // Playback.
  var now = t0, playing = false, last = null, frame = -1;
  function frameAt(t) {
    var lo = 0, hi = N - 1;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (T[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  function seek(t) {
    now = Math.min(t1, Math.max(t0, t));
    var f = frameAt(now);
    if (f !== frame) { frame = f; show(f); }
    $('scrub').value = now;
    $('cursor').style.left = (100 * (now - t0) / span) + '%';
    var label = '';
    S.segments.forEach(function (g) { if (now >= g.begin && now < g.end) label = g.label; });
    $('clock').textContent = now.toFixed(2) + ' / ' + t1.toFixed(2) + ' s' + (label ? '  ' + label : '');
    document.body.setAttribute('data-frame', String(frame));
    render();
  }
  function tick(stamp) {
    if (!playing) return;
    if (last !== null) seek(now + (stamp - last) / 1000);
    last = stamp;
    if (now >= t1) { pause(); return; }
    requestAnimationFrame(tick);
  }
  function play() {
    if (now >= t1) seek(t0);
    playing = true;
    last = null;
    $('play').textContent = 'Pause';
    requestAnimationFrame(tick);
  }
  function pause() { playing = false; $('play').textContent = 'Play'; }
  $('play').addEventListener('click', function () { if (playing) pause(); else play(); });
  $('scrub').min = t0;
  $('scrub').max = t1;
  $('scrub').addEventListener('input', function () { pause(); seek(parseFloat(this.value)); });
  document.addEventListener('keydown', function (e) {
    if (e.code === 'Space' && e.target.tagName !== 'BUTTON') { e.preventDefault(); if (playing) pause(); else play(); }
  });
  function fromHash() {
    var m = /(?:^#|&)t=([-+0-9.eE]+)/.exec(location.hash);
    if (m) { pause(); seek(parseFloat(m[1])); return true; }
    return false;
  }
  window.addEventListener('hashchange', fromHash);
  resize();
  if (!fromHash()) { seek(t0); play(); }
  document.body.setAttribute('data-ready', 'yes');
})();
)js";
