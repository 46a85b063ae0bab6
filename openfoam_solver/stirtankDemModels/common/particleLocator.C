/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "particleLocator.H"
#include "cyclicPolyPatch.H"
#include "processorPolyPatch.H"
#include "processorCyclicPolyPatch.H"
#include "Random.H"
#include "Pstream.H"

namespace
{

//- An octree over the given faces of mesh (null when there are none)
Foam::autoPtr<Foam::indexedOctree<Foam::treeDataFace>> faceTree
(
    const Foam::fvMesh& mesh,
    const Foam::labelList& faces
)
{
    using namespace Foam;
    if (faces.empty())
    {
        return nullptr;
    }
    Random rnd(123);
    return autoPtr<indexedOctree<treeDataFace>>::New
    (
        treeDataFace(true, mesh, faces),
        treeBoundBox(mesh.points()).extend(rnd, 1e-4),
        8, 10, 3.0
    );
}

} // namespace


Foam::particleLocator::particleLocator(const fvMesh& mesh)
:
    mesh_(mesh),
    // Face planes, not the default tet decomposition: every cell this
    // solver meets is convex (gmsh tets, blockMesh hexes), where the plane
    // test is exact, and the octree's point-in-cell tests by tets were
    // 7 % of a rank's time on the thesis run (the divided model's points)
    search_(mesh, polyMesh::FACE_PLANES),
    bounds_(mesh.points(), false),
    globalBounds_(mesh.points(), true),
    periodic_(false),
    coupledFace_(mesh.nFaces(), false),
    rankBounds_(Pstream::nProcs()),
    patchTo_(Pstream::nProcs(), label(-1))
{
    // A little slack so points on the boundary are not rejected
    bounds_.inflate(1e-6);
    DynamicList<label> processorFaces;
    DynamicList<label> wallFaces;
    for (const polyPatch& pp : mesh.boundaryMesh())
    {
        if (isA<cyclicPolyPatch>(pp) && pp.size())
        {
            const vector n = pp.faceNormals()[0];
            for (direction d = 0; d < 3; ++d)
            {
                periodic_[d] = periodic_[d] || mag(n[d]) > 1 - 1e-6;
            }
        }
        if (pp.coupled())
        {
            SubList<bool>(coupledFace_, pp.size(), pp.start()) = true;
        }
        if (isA<processorPolyPatch>(pp))
        {
            processorFaces.append(identity(pp.size(), pp.start()));
            if (!isA<processorCyclicPolyPatch>(pp))
            {
                patchTo_[refCast<const processorPolyPatch>(pp).neighbProcNo()] =
                    pp.index();
            }
        }
        else if (!pp.coupled())
        {
            wallFaces.append(identity(pp.size(), pp.start()));
        }
    }
    const cellList& cells = mesh.cells();
    cellFaceStart_.setSize(mesh.nCells() + 1);
    label nCellFaces = 0;
    forAll(cells, celli)
    {
        cellFaceStart_[celli] = nCellFaces;
        nCellFaces += cells[celli].size();
    }
    cellFaceStart_[mesh.nCells()] = nCellFaces;
    cellFaces_.setSize(nCellFaces);
    forAll(cells, celli)
    {
        label j = cellFaceStart_[celli];
        for (const label facei : cells[celli])
        {
            cellFace& f = cellFaces_[j++];
            f.Sf = mesh.faceAreas()[facei];
            f.Cf = mesh.faceCentres()[facei];
            f.magSf = mag(f.Sf);
            f.face = facei;
            f.own = mesh.faceOwner()[facei] == celli;
            f.across =
                !mesh.isInternalFace(facei) ? label(-1)
              : f.own ? mesh.faceNeighbour()[facei] : mesh.faceOwner()[facei];
            f.coupled = coupledFace_[facei];
        }
    }
    for (direction d = 0; d < 3; ++d)
    {
        reduce(periodic_[d], orOp<bool>());
    }
    {
        Random rnd(261782);
        treeBoundBox bb(treeBoundBox(mesh.points()).extend(rnd, 1e-4));
        bb.min() -= point::uniform(ROOTVSMALL);
        bb.max() += point::uniform(ROOTVSMALL);
        cellTree_ = autoPtr<indexedOctree<treeDataCell>>::New
        (
            treeDataCell(true, mesh, polyMesh::FACE_PLANES),
            bb,
            8, 10, 6.0
        );
    }
    rankBounds_[Pstream::myProcNo()] = bounds_;
    Pstream::gatherList(rankBounds_);
    Pstream::scatterList(rankBounds_);
    processorFaces_ = faceTree(mesh, processorFaces);
    wallFaces_ = faceTree(mesh, wallFaces);
    if (processorFaces_.valid())
    {
        const vectorField& C = mesh.cellCentres();
        processorDistance_.setSize(mesh.nCells());
        forAll(C, celli)
        {
            const pointIndexHit hit = processorFaces_->findNearest(C[celli], GREAT);
            processorDistance_[celli] =
                hit.hit() ? mag(hit.hitPoint() - C[celli]) : GREAT;
        }
    }
}


Foam::point Foam::particleLocator::wrap(const point& p) const
{
    point q(p);
    for (direction d = 0; d < 3; ++d)
    {
        if (periodic_[d])
        {
            const scalar lo = globalBounds_.min()[d];
            const scalar span = globalBounds_.max()[d] - lo;
            q[d] = lo + (q[d] - lo) - span*std::floor((q[d] - lo)/span);
        }
    }
    return q;
}


Foam::label Foam::particleLocator::findNearWall
(
    const point& x,
    const scalar tol,
    scalar& distance
) const
{
    // The distance to the face itself, not to its plane with an in-plane
    // allowance: a bead centre 9 um inside a thesis blade, over the edge of
    // two coplanar triangles, was 3.37 mm in-plane from the centre of the
    // one found (sqrt(area) + r = 3.34 mm) and was counted lost
    distance = GREAT;
    if (!wallFaces_.valid())
    {
        return -1;
    }
    const point p(wrap(x));
    if (!bounds_.overlaps(p, sqr(tol)))
    {
        return -1;
    }
    const pointIndexHit hit = wallFaces_->findNearest(p, sqr(tol));
    if (!hit.hit())
    {
        return -1;
    }
    distance = mag(hit.hitPoint() - p);
    const label facei = wallFaces_->shapes().faceLabels()[hit.index()];
    return mesh_.faceOwner()[facei];
}


bool Foam::particleLocator::crossedFaces
(
    const point& x,
    const scalar r,
    const label cell,
    DynamicList<label>& across,
    DynamicList<scalar>& depths
) const
{
    across.clear();
    depths.clear();
    const point p(wrap(x));
    for (label j = cellFaceStart_[cell]; j < cellFaceStart_[cell + 1]; ++j)
    {
        const cellFace& f = cellFaces_[j];
        if (f.magSf < VSMALL)
        {
            return false;
        }
        const scalar d = (f.own ? 1.0 : -1.0)*(f.Sf & (f.Cf - p))/f.magSf;
        if (d < r)
        {
            if (f.coupled)
            {
                return false;
            }
            across.append(f.across);
            depths.append(d);
        }
    }
    return true;
}


bool Foam::particleLocator::inCell(const point& p, const label celli) const
{
    for (label j = cellFaceStart_[celli]; j < cellFaceStart_[celli + 1]; ++j)
    {
        const cellFace& f = cellFaces_[j];
        const vector proj = p - f.Cf;
        const vector normal = f.own ? f.Sf : -f.Sf;
        if ((normal & proj) > 0)
        {
            return false;
        }
    }
    return true;
}


Foam::label Foam::particleLocator::findNear
(
    const point& x,
    const label cell
) const
{
    if (cell < 0)
    {
        return find(x, cell);
    }
    const point p(wrap(x));
    bool inside = true;
    // Beyond a wall or processor face of the cell: the point is outside this
    // rank's fluid there, and meshSearch's walk and octree (the costliest
    // part of the divided model on the thesis mesh) would only confirm it,
    // or find a cell across a thin blade that the bead does not reach
    bool beyondOwnBoundary = false;
    for (label j = cellFaceStart_[cell]; j < cellFaceStart_[cell + 1]; ++j)
    {
        const cellFace& f = cellFaces_[j];
        const scalar s = (p - f.Cf) & f.Sf;
        if ((f.own ? s : -s) <= 0)
        {
            continue;
        }
        inside = false;
        if (f.across < 0)
        {
            const polyPatch& pp =
                mesh_.boundaryMesh()[mesh_.boundaryMesh().whichPatch(f.face)];
            // cyclic faces wrap: the point may be in a cell far away
            beyondOwnBoundary =
                beyondOwnBoundary
             || !pp.coupled() || isA<processorPolyPatch>(pp);
        }
        else if (inCell(p, f.across))
        {
            return f.across;
        }
    }
    if (inside)
    {
        return cell;
    }
    // Near an edge or a corner: the cells that share a point with cell
    for (const label pointi : mesh_.cellPoints()[cell])
    {
        for (const label c : mesh_.pointCells()[pointi])
        {
            if (c != cell && inCell(p, c))
            {
                return c;
            }
        }
    }
    return beyondOwnBoundary ? -1 : find(x, cell);
}


Foam::label Foam::particleLocator::find(const point& x, const label seed) const
{
    const point p(wrap(x));
    if (!bounds_.contains(p))
    {
        return -1;
    }
    if (seed >= 0 && inCell(p, seed))
    {
        return seed;
    }
    // The walk from the seed stops at walls (shaft, blades, baffles are
    // holes in the fluid): then search the octree
    const label walked = seed >= 0 ? search_.findCell(p, seed, true) : -1;
    return walked >= 0 ? walked : cellTree_->findInside(p);
}


Foam::label Foam::particleLocator::walk
(
    const point& from,
    const label cell,
    const point& to,
    label& exitFace
) const
{
    // In a convex cell the segment leaves by the face whose plane it meets
    // first among those it heads out through; none before `to`: the cell
    // holds it. Cells this solver meets have at most a few dozen faces and
    // a bead's points lie within a radius, so a few cells at most
    exitFace = -1;
    const vector d(to - from);
    label c = cell;
    for (label step = 0; step < 64; ++step)
    {
        scalar first = 1;
        const cellFace* exit = nullptr;
        for (label j = cellFaceStart_[c]; j < cellFaceStart_[c + 1]; ++j)
        {
            const cellFace& f = cellFaces_[j];
            const scalar sign = f.own ? 1 : -1;
            const scalar toward = sign*(d & f.Sf);
            if (toward <= 0)
            {
                continue;
            }
            const scalar at = sign*((f.Cf - from) & f.Sf)/toward;
            if (at < first)
            {
                first = at;
                exit = &f;
            }
        }
        if (!exit)
        {
            return c;
        }
        if (exit->across < 0)
        {
            exitFace = exit->face;
            return -1;
        }
        c = exit->across;
    }
    return -1;
}
