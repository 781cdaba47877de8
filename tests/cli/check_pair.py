"""`p2m pair` end to end: the JSON contract, the matrix of each dog source set (each clip alone and
all together) against each biped and quadruped target, the refusals naming the file at fault, and
the pairing options shared with `p2m train`. Standard library only.

usage: check_pair.py P2M TEST_DATA_DIR SHARED_DATA_DIR"""
import json
import pathlib
import sys

from cli_checks import Checks

p2m, fixtures, shared = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
c = Checks(p2m, timeout=120)
dogs = sorted((shared / 'dog').glob('*.bvh'))
# (target, feet, final slots): quadrupeds stand on four feet; a tail on both sides adds a slot.
targets = [('gltf/Fox.glb', 4, 9), ('gltf/BrainStem.glb', 2, 8), ('gltf/CesiumMan.glb', 2, 8),
           ('zoo/ganimator_Elephant_idle1.bvh', 4, 9), ('zoo/truebones_Chicken_Walk.bvh', 2, 9),
           ('zoo/truebones_Chicken_IdlePecking.bvh', 2, 9), ('zoo/truebones_Chicken_TPOSE.bvh', 2, 9)]
targets += [(f'human/{p.name}', 2, 8) for p in sorted((shared / 'human').glob('*.bvh'))]


def pair_json(sources, target, *extra):
    r = c.run('pair', '--source', *sources, '--target', target, '--json', *extra)
    if r.returncode != 0:
        return None, r.stderr.strip()
    return json.loads(r.stdout), ''


# The whole matrix for the set of all dog clips, and each clip alone against two targets (one
# quadruped, one biped): the C++ matrix test covers every cell in memory.
cells = [(dogs, t) for t in targets] + [([d], t) for d in dogs for t in (targets[0], targets[-1])]
for sources, (target, feet, slots) in cells:
    name = f'{"all dogs" if len(sources) > 1 else sources[0].name} x {target}'
    j, err = pair_json(sources, shared / target)
    c.check(name + ' pairs', j is not None, err)
    if j is None:
        continue
    c.check(name + ' foot roles', len(j['foot_roles']) == feet, j['foot_roles'])
    c.check(name + ' final slots', j['final_slots'] == slots and j['source']['level_slots'][-1] == slots
            and j['target']['level_slots'][-1] == slots, (j['final_slots'], j['source']['level_slots']))
    c.check(name + ' end-effectors: feet first, one per role',
            [e['role'] for e in j['end_effectors']][:feet] == j['foot_roles']
            and len({e['role'] for e in j['end_effectors']}) == len(j['end_effectors']), j['end_effectors'])
    kept = {n for ch in j['target']['chains'] for n in ch['joints']}
    c.check(name + ' end-effectors lie on the kept chains',
            all(e['target'] in kept for e in j['end_effectors']), j['end_effectors'])
    c.check(name + ' dropped joints are not kept', not kept & set(j['target']['dropped']), j['target']['dropped'])

# Inspect and pair name the same feet (the one analysis of a side).
for target, feet, _ in targets:
    j, err = pair_json([shared / 'dog/D1_010_KAN01_002.bvh'], shared / target)
    r = c.run('inspect', shared / target, '--json')
    c.check(f'{target}: inspect and pair name the same feet',
            j is not None and r.returncode == 0 and json.loads(r.stdout)['feet'] == j['target']['feet'],
            (err, r.stdout[:200]))

# Refusals: one stderr line, naming the file whose chains cannot be matched and listing them.
crab = shared / 'zoo/ganimator_Crab-dance-long.bvh'
c.expect_error('crab as target', ['pair', '--source', *dogs, '--target', crab], f'{crab}: no pairing: the chains differ')
c.expect_error('crab lists its legs', ['pair', '--source', *dogs, '--target', crab],
               'DEF_BN_Leg_L_11..DEF_BN_Leg_L_15_end_End')
c.expect_error('crab as source', ['pair', '--source', crab, '--target', shared / 'gltf/Fox.glb'], f'{crab}: no pairing')
chain = fixtures / 'bvh/single_chain.bvh'
c.expect_error('a single chain', ['pair', '--source', *dogs, '--target', chain],
               f'{chain}: no pairing: the skeleton never branches; expected a body with limbs, found a single chain '
               'of 4 joints (Hips..Neck_End)')

# The pairing options are train's.
chicken = shared / 'zoo/truebones_Chicken_Walk.bvh'
j, err = pair_json([dogs[0]], chicken, '--target-ee', 'head=Bip01_Neck2', '--source-drop', 'Tail')
c.check('--target-ee ends the head chain there', j is not None and
        [e['target'] for e in j['end_effectors'] if e['role'] == 'head'] == ['Bip01_Neck2'], err)
c.check('--source-drop drops the tail on both sides', j is not None and 'tail' not in j['foot_roles'] and
        all(e['role'] != 'tail' for e in j['end_effectors']) and 'Tail' in j['source']['dropped'], err)
c.expect_error('bad --source-ee', ['pair', '--source', dogs[0], '--target', chicken, '--source-ee', 'paw=Head'],
               'ROLE=JOINT')
c.expect_error('--target-drop naming no joint', ['pair', '--source', dogs[0], '--target', chicken,
                                                 '--target-drop', 'NoSuchJoint'], 'NoSuchJoint')
c.expect_error('missing --target', ['pair', '--source', dogs[0]], '--target')
sys.exit(c.finish())
