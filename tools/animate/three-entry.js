// The parts of three.js that tools/animate/page.js uses. esbuild bundles this file into
// vendor/three.iife.min.js (a global THREE, no module loader, no network); see vendor/README.md.
// Add a name here, and rebuild, when page.js needs another one.
export {
  AmbientLight,
  BoxGeometry,
  Color,
  CylinderGeometry,
  DirectionalLight,
  ExtrudeGeometry,
  GridHelper,
  Group,
  Mesh,
  MeshStandardMaterial,
  PerspectiveCamera,
  PlaneGeometry,
  Scene,
  Shape,
  SphereGeometry,
  Vector3,
  WebGLRenderer,
} from 'three';
