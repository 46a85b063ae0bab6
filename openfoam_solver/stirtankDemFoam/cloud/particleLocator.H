/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::particleLocator

Description
    Finds the local cell holding a point, fast for particles that moved
    little: the last known cell is tried first, then a walk from it, then
    the octree (the walk alone fails behind internal walls). Points outside this rank's bounding box are rejected
    without a search (every rank sees every particle).

    Axes closed by cyclic patches are periodic: LIGGGHTS lets a particle
    stray past the box between re-neighbourings, so points are wrapped
    into the global box along those axes before the search.

\*---------------------------------------------------------------------------*/

#ifndef particleLocator_H
#define particleLocator_H

#include "fvMesh.H"
#include "meshSearch.H"
#include "boundBox.H"
#include "cyclicPolyPatch.H"
#include "processorPolyPatch.H"
#include "indexedOctree.H"
#include "treeDataFace.H"
#include "Random.H"

namespace Foam
{

class particleLocator
{
    const fvMesh& mesh_;
    meshSearch search_;
    boundBox bounds_;
    boundBox globalBounds_;
    FixedList<bool, 3> periodic_;
    //- This rank's processor-boundary faces (none in a serial run)
    autoPtr<indexedOctree<treeDataFace>> processorFaces_;

    point wrap(const point& p) const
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

public:

    const fvMesh& mesh() const
    {
        return mesh_;
    }

    explicit particleLocator(const fvMesh& mesh)
    :
        mesh_(mesh),
        // Face planes, not the default tet decomposition: every cell this
        // solver meets is convex (gmsh tets, blockMesh hexes), where the plane
        // test is exact, and the octree's point-in-cell tests by tets were
        // 7 % of a rank's time on the thesis run (the divided model's points)
        search_(mesh, polyMesh::FACE_PLANES),
        bounds_(mesh.points(), false),
        globalBounds_(mesh.points(), true),
        periodic_(false)
    {
        // A little slack so points on the boundary are not rejected
        bounds_.inflate(1e-6);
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
        }
        for (direction d = 0; d < 3; ++d)
        {
            reduce(periodic_[d], orOp<bool>());
        }
        DynamicList<label> faces;
        for (const polyPatch& pp : mesh.boundaryMesh())
        {
            if (isA<processorPolyPatch>(pp))
            {
                faces.append(identity(pp.size(), pp.start()));
            }
        }
        if (faces.size())
        {
            Random rnd(123);
            processorFaces_.reset
            (
                new indexedOctree<treeDataFace>
                (
                    treeDataFace(true, mesh, faces),
                    treeBoundBox(mesh.points()).extend(rnd, 1e-4),
                    8, 10, 3.0
                )
            );
        }
    }

    //- Can the sphere (x, r), centred in no local cell, still overlap a
    //  local cell? Only through one of this rank's processor faces (walls
    //  aside): every rank sees every particle, and on each the divided
    //  model would otherwise search 19 points of every particle whose
    //  sphere is inside its (ragged, overlapping) bounding box
    bool reachesFromOutside(const point& x, const scalar r) const
    {
        if (!processorFaces_.valid())
        {
            return false;
        }
        const point p(wrap(x));
        if (!bounds_.overlaps(p, sqr(r)))
        {
            return false;
        }
        return processorFaces_->findNearest(p, sqr(r)).hit();
    }

    //- A point just outside a wall (a particle pressed into it by a contact,
    //  or a faceted wall between DEM and fluid) belongs to the wall cell:
    //  the owner of the nearest non-coupled boundary face whose plane lies
    //  within tol of the point. -1 if there is none.
    label findNearWall(const point& x, const scalar tol) const
    {
        const point p(wrap(x));
        if (!bounds_.contains(p))
        {
            return -1;
        }
        const label facei = search_.findNearestBoundaryFace(p, -1, true);
        if (facei < 0)
        {
            return -1;
        }
        const polyPatch& pp =
            mesh_.boundaryMesh()[mesh_.boundaryMesh().whichPatch(facei)];
        if (pp.coupled())
        {
            return -1;
        }
        const vector& Sf = mesh_.faceAreas()[facei];
        const scalar magSf = mag(Sf);
        const vector d = p - mesh_.faceCentres()[facei];
        const scalar normal = mag(d & Sf)/magSf;
        const scalar inPlane = mag(d - (d & Sf)*Sf/sqr(magSf));
        if (normal <= tol && inPlane <= Foam::sqrt(magSf) + tol)
        {
            return mesh_.faceOwner()[facei];
        }
        return -1;
    }

    //- The faces of cell that the sphere (x, r) centred in it crosses, with
    //  the distance from the centre to each face's plane; false when one of
    //  them is a processor or cyclic face (the part beyond belongs to a cell
    //  of another rank or far away). Why: in a convex cell the part of a
    //  sphere beyond one face plane is a spherical cap that lies against
    //  that face alone when no other plane is crossed, and nearly so near an
    //  edge, so the divided model needs no per-point search for it
    bool crossedFaces
    (
        const point& x,
        const scalar r,
        const label cell,
        DynamicList<label>& faces,
        DynamicList<scalar>& depths
    ) const
    {
        faces.clear();
        depths.clear();
        const point p(wrap(x));
        for (const label facei : mesh_.cells()[cell])
        {
            const vector& Sf = mesh_.faceAreas()[facei];
            const scalar magSf = mag(Sf);
            if (magSf < VSMALL)
            {
                return false;
            }
            const bool own = mesh_.faceOwner()[facei] == cell;
            const scalar d =
                (own ? 1.0 : -1.0)*(Sf & (mesh_.faceCentres()[facei] - p))/magSf;
            if (d < r)
            {
                if
                (
                    !mesh_.isInternalFace(facei)
                 && mesh_.boundaryMesh()
                    [
                        mesh_.boundaryMesh().whichPatch(facei)
                    ].coupled()
                )
                {
                    return false;
                }
                faces.append(facei);
                depths.append(d);
            }
        }
        return true;
    }

    //- Local cell holding a point near cell (a point within a particle
    //  radius of a centre in cell, or a particle that was in cell a coupling
    //  step ago): cell itself, else the neighbour across
    //  a face whose plane the point lies beyond, else the general search.
    //  Why: the divided model samples points around every particle that is
    //  not wholly inside its cell; nearly all of them lie in the cell or one
    //  face away or in a cell sharing one of its points; meshSearch's walk
    //  and octree (which test cells by tet decomposition) cost far more
    label findNear(const point& x, const label cell) const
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
        for (const label facei : mesh_.cells()[cell])
        {
            const bool own = mesh_.faceOwner()[facei] == cell;
            const scalar s =
                (p - mesh_.faceCentres()[facei]) & mesh_.faceAreas()[facei];
            if ((own ? s : -s) <= 0)
            {
                continue;
            }
            inside = false;
            if (!mesh_.isInternalFace(facei))
            {
                const polyPatch& pp =
                    mesh_.boundaryMesh()[mesh_.boundaryMesh().whichPatch(facei)];
                // cyclic faces wrap: the point may be in a cell far away
                beyondOwnBoundary =
                    beyondOwnBoundary
                 || !pp.coupled() || isA<processorPolyPatch>(pp);
            }
            else
            {
                const label nb =
                    own
                  ? mesh_.faceNeighbour()[facei]
                  : mesh_.faceOwner()[facei];
                if (mesh_.pointInCell(p, nb, polyMesh::FACE_PLANES))
                {
                    return nb;
                }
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
                if (c != cell && mesh_.pointInCell(p, c, polyMesh::FACE_PLANES))
                {
                    return c;
                }
            }
        }
        return beyondOwnBoundary ? -1 : find(x, cell);
    }

    //- Local cell holding p, or -1; seed is a cell that may hold it
    label find(const point& x, const label seed) const
    {
        const point p(wrap(x));
        if (!bounds_.contains(p))
        {
            return -1;
        }
        if (seed >= 0 && mesh_.pointInCell(p, seed, polyMesh::FACE_PLANES))
        {
            return seed;
        }
        // The walk from the seed stops at walls (shaft, blades, baffles are
        // holes in the fluid): then search the octree
        const label walked = seed >= 0 ? search_.findCell(p, seed, true) : -1;
        return walked >= 0 ? walked : search_.findCell(p, -1, true);
    }
};

} // namespace Foam

#endif
