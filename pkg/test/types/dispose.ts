// `using` releases a patch at the end of the block (TypeScript >= 5.2 with the esnext.disposable
// lib; the package declares `[Symbol.dispose]` on NurbsPatch).
import { NurbsPatch } from 'nurbs-patch';

export function triangleCount(json: string): number {
  using patch = NurbsPatch.fromJSON(json);
  return patch.tessellate({ tolerance: 0.01 }).indices.length / 3;
}

const n = triangleCount('{"nu":2,"nv":2,"uorder":2,"vorder":2,"uknot":[0,0,1,1],"vknot":[0,0,1,1],"P":[0,0,0,1,0,0,0,1,0,1,1,0]}');
if (!(n >= 2)) throw new Error(`dispose.ts: ${n} triangles`);
