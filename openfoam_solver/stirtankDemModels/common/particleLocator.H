/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::particleLocator

Description
    Finds the local cell holding a point, fast for particles that moved
    little: the last known cell is tried first, then a walk from it, then
    the octree (the walk alone fails behind internal walls). Points outside
    this rank's bounding box are rejected without a search.

    Every rank's bounding box is known to all, so that a bead outside this
    rank's cells is handed only to the ranks that may hold it, and a bead
    whose sphere reaches past this rank's box only to those it reaches.

    Axes closed by cyclic patches are periodic: LIGGGHTS lets a particle
    stray past the box between re-neighbourings, so points are wrapped
    into the global box along those axes before the search.

\*---------------------------------------------------------------------------*/

#ifndef particleLocator_H
#define particleLocator_H

#include "fvMesh.H"
#include "meshSearch.H"
#include "boundBox.H"
#include "couplingTools.H"
#include "indexedOctree.H"
#include "treeDataFace.H"
#include "treeDataCell.H"

namespace Foam
{

class particleLocator
{
    const fvMesh& mesh_;
    meshSearch search_;
    boundBox bounds_;
    boundBox globalBounds_;
    FixedList<bool, 3> periodic_;
    //- Per face: is it a coupled boundary face?
    boolList coupledFace_;
    //- Every rank's bounds_, by rank
    List<boundBox> rankBounds_;
    //- The cells, for a point with no cell near it: meshSearch's own tree,
    //  built the same way but keeping each cell's bounding box (meshSearch
    //  works it out again at every test: 2 % of a thesis step)
    autoPtr<indexedOctree<treeDataCell>> cellTree_;
    //- Per rank: this rank's processor patch to it (-1: none; a
    //  processorCyclic patch is not counted)
    labelList patchTo_;
    //- This rank's processor-boundary faces (none in a serial run)
    autoPtr<indexedOctree<treeDataFace>> processorFaces_;
    //- Per cell: the distance from its centre to the nearest of them (empty
    //  without them). Why: the bounds test passes every bead of the rank, and
    //  the tree query per bead was 60 % of the void fraction at np 2 on the
    //  thesis run (perf at 10 DEM steps per coupling step); a bead farther from the centre than
    //  this less its radius reaches none, with no query
    scalarField processorDistance_;
    //- This rank's wall faces (every non-coupled boundary face)
    autoPtr<indexedOctree<treeDataFace>> wallFaces_;

    //- One face of a cell as the per-bead tests read it
    struct cellFace
    {
        vector Sf;
        point Cf;
        scalar magSf;
        label face;
        //- The cell across the face (-1: a boundary face)
        label across;
        //- Does the cell own the face?
        bool own;
        bool coupled;
    };
    //- Every cell's faces in one block (cellFaceStart_[celli] on, in the
    //  order of mesh.cells()[celli]; the mesh does not move). Why: read
    //  through the cell's face list, each face's area, centre, owner and
    //  flags are six scattered loads on a mesh numbered otherwise than the
    //  beads; crossedFaces and findNear were half the coupling's own time on
    //  the thesis run (perf, before the blocks). find and walk read them too
    List<cellFace> cellFaces_;
    labelList cellFaceStart_;

    point wrap(const point& p) const;

    //- primitiveMesh::pointInCell on the face blocks: the same test, in the
    //  same order and arithmetic
    bool inCell(const point& p, const label celli) const;

public:

    explicit particleLocator(const fvMesh& mesh);

    const fvMesh& mesh() const
    {
        return mesh_;
    }

    //- Is the face on a coupled (processor or cyclic) patch?
    bool coupled(const label facei) const
    {
        return coupledFace_[facei];
    }

    //- The other ranks whose bounding box holds the point: those that may
    //  hold a bead this rank does not
    void ranksHolding(const point& x, DynamicList<label>& ranks) const;

    //- Is one of this rank's processor faces within r of x, so that the
    //  sphere (x, r) may reach another rank's cells? cell: a local cell near
    //  x (x's own, for a bead), which settles most beads without a search
    bool reachesFromOutside
    (
        const point& x,
        const scalar r,
        const label cell = -1
    ) const;

    //- A point just outside the fluid (a particle pressed into a wall by a
    //  contact, a faceted wall between DEM and fluid, or a bead crossing a
    //  frozen MRF blade that its rotating DEM twin has left) belongs to the
    //  wall cell: the owner of this rank's nearest wall face, if that face
    //  is within tol of the point. -1 if there is none; distance gets the
    //  point's distance to that face (so that ranks can agree on one)
    label findNearWall(const point& x, const scalar tol, scalar& distance) const;

    //- Ask for cell's face block ahead of its use (couplingTools' prefetch)
    void prefetch(const label celli) const
    {
        if (celli >= 0)
        {
            prefetchRange
            (
                cellFaces_.cdata() + cellFaceStart_[celli],
                cellFaces_.cdata() + cellFaceStart_[celli + 1]
            );
        }
    }

    //- The faces of cell that the sphere (x, r) centred in it crosses, as
    //  the cell across each (-1: a wall face), with the distance from the
    //  centre to each face's plane; false when one of them is a processor
    //  or cyclic face (the part beyond belongs to a cell of another rank or
    //  far away). Why: in a convex cell the part of a
    //  sphere beyond one face plane is a spherical cap that lies against
    //  that face alone when no other plane is crossed, and nearly so near an
    //  edge, so the divided model needs no per-point search for it
    bool crossedFaces
    (
        const point& x,
        const scalar r,
        const label cell,
        DynamicList<label>& across,
        DynamicList<scalar>& depths
    ) const;

    //- Local cell holding a point near cell (a point within a particle
    //  radius of a centre in cell, or a particle that was in cell a coupling
    //  step ago): cell itself, else the neighbour across a face whose plane
    //  the point lies beyond, else the general search. Why: the divided
    //  model samples points around every particle that is not wholly inside
    //  its cell; nearly all of them lie in the cell or one face away or in a
    //  cell sharing one of its points; meshSearch's walk and octree cost far
    //  more
    label findNear(const point& x, const label cell) const;

    //- Local cell holding p, or -1; seed is a cell that may hold it
    label find(const point& x, const label seed) const;

    //- The cell holding to, found by walking from cell (which holds from)
    //  along the straight segment, face by face; -1 when the segment leaves
    //  this rank's fluid first, with exitFace the boundary face it leaves by
    //  (a wall, processor or cyclic face; -1 when the walk did not end).
    //  Why: a point of a bead near a processor face that lies in another
    //  rank's cells is found in a few face tests, with the face it crossed
    //  (findNear tests ~80 cells around before it gives up)
    label walk
    (
        const point& from,
        const label cell,
        const point& to,
        label& exitFace
    ) const;

    //- A face of a processor patch to a rank (not a processorCyclic one):
    //  that rank, and the face's index in the patch; false for any other
    //  face. Both sides of a processor boundary list its faces in the same
    //  order, so the index names the face on the other rank too
    bool acrossRanks(const label facei, label& proci, label& index) const;

    //- The local face that rank proci calls index (acrossRanks there)
    label faceFrom(const label proci, const label index) const;
};

} // namespace Foam

#endif
