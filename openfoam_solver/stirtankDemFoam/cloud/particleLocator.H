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

namespace Foam
{

class particleLocator
{
    const fvMesh& mesh_;
    meshSearch search_;
    boundBox bounds_;
    boundBox globalBounds_;
    FixedList<bool, 3> periodic_;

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

    explicit particleLocator(const fvMesh& mesh)
    :
        mesh_(mesh),
        search_(mesh),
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

    //- Does the sphere (x, r) lie wholly inside cell? Distance to every face
    //  plane at least r: the same face-plane test pointInCell(FACE_PLANES)
    //  applies to a point, so a model that samples points inside the sphere
    //  finds them all in this cell and can skip the per-point search
    bool sphereInCell(const point& x, const scalar r, const label cell) const
    {
        const point p(wrap(x));
        const labelList& faces = mesh_.cells()[cell];
        for (const label facei : faces)
        {
            const vector& Sf = mesh_.faceAreas()[facei];
            const scalar magSf = mag(Sf);
            if (magSf < VSMALL)
            {
                return false;
            }
            // outward from this cell: Sf points out of the owner
            const scalar sign = (mesh_.faceOwner()[facei] == cell) ? 1.0 : -1.0;
            const scalar d = sign*(Sf & (mesh_.faceCentres()[facei] - p))/magSf;
            if (d < r)
            {
                return false;
            }
        }
        return true;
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
