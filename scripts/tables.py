#!/usr/bin/python3
"""Print the paper's Table 1 (cure loops) and Table 2 (volumes) as markdown from mmmesh --stats.

usage: scripts/tables.py out/brodmann.json
"""
import json
import sys

s = json.load(open(sys.argv[1]))
print('Table 1, tiny-region loops (per outer iteration):\n')
print('| iteration | loop | threshold | regions | removed | voxels relabelled |')
print('|---|---|---|---|---|---|')
for r in s.get('tinyRegionLoops', []):
    print('| %d | %d | %d | %d | %d | %d |' % (r['Iteration'], r['Loop'], r['Threshold'], r['Regions'],
                                            r['RegionsRemoved'], r['VoxelsRelabelled']))
print('\nTable 1, non-manifold loops:\n')
print('| iteration | loop | non-manifold vertices | non-manifold edges | voxels relabelled |')
print('|---|---|---|---|---|')
for r in s.get('nonManifoldLoops', []):
    print('| %d | %d | %d | %d | %d |' % (r['Iteration'], r['Loop'], r['NonManifoldVertices'],
                                       r['NonManifoldEdges'], r['VoxelsRelabelled']))
print('\nTable 2, volumes (mm^3) after the flow beside the voxel volumes:\n')
mats = s['materials']
print('| area | voxel volume | mesh volume | error % | area | voxel volume | mesh volume | error % |')
print('|---|---|---|---|---|---|---|---|')
half = (len(mats) + 1) // 2
for i in range(half):
    cells = []
    for m in (mats[i], mats[i + half] if i + half < len(mats) else None):
        if m is None:
            cells += ['', '', '', '']
        else:
            cells += [m['Name'], '%.1f' % m['VoxelVolume'], '%.3f' % m['Volume'],
                      '%.5f' % (100 * m['RelativeVolumeError'])]
    print('| ' + ' | '.join(cells) + ' |')
tv = sum(m['VoxelVolume'] for m in mats)
tm = sum(m['Volume'] for m in mats)
print('| **total** | %.1f | %.3f | %.5f |  |  |  |  |' % (tv, tm, 100 * (tm - tv) / tv))
