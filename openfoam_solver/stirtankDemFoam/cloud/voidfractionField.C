/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "voidfractionField.H"
#include "couplingTools.H"
#include "Pstream.H"
#include "rankExchange.H"
#include "HashSet.H"

Foam::voidfractionField::voidfractionField
(
    const dictionary& dict,
    const particleLocator& locator,
    const fieldSmoother& smoother,
    volScalarField& voidfraction
)
:
    mesh_(voidfraction.mesh()),
    voidfraction_(voidfraction),
    voidfractionMin_(dict.getOrDefault<scalar>("voidfractionMin", 0.3)),
    model_(voidFractionModel::New(dict, locator)),
    smoother_(smoother),
    // By default a cell holds at most what the fluid's lower bound lets it:
    // only volume that the bound would otherwise throw away is moved
    packing_
    (
        mesh_, dict.getOrDefault<scalar>("packingLimit", 1 - voidfractionMin_)
    ),
    locator_(locator),
    lastMaxTag_(0),
    nPresentPrev_(-1),
    xPrev_(),
    rPrev_(),
    cellsPrev_(),
    tagsPrev_(),
    nInserted_(0),
    nRemoved_(0),
    rawMin_(1),
    rawMinCell_(-1),
    min_(1)
{
    if (voidfractionMin_ <= 0 || voidfractionMin_ >= 1)
    {
        FatalIOErrorInFunction(dict)
            << "voidfractionMin " << voidfractionMin_ << " outside (0, 1)"
            << exit(FatalIOError);
    }
}


Foam::List<Foam::DynamicList<Foam::scalar>>
Foam::voidfractionField::placeTheirPieces
(
    const List<scalarList>& theirs,
    scalarField& solid
) const
{
    List<DynamicList<scalar>> replies(Pstream::nProcs());
    const vectorField& Cf = mesh_.faceCentres();
    forAll(theirs, proci)
    {
        if (proci == Pstream::myProcNo())
        {
            continue;
        }
        const scalarList& h = theirs[proci];
        label bead = -1;
        scalar placed = 0;
        for (label j = 0; j + 6 <= h.size(); j += 6)
        {
            if (label(h[j + 5]) != bead)
            {
                if (placed > 0)
                {
                    replies[proci].append(scalar(bead));
                    replies[proci].append(placed);
                }
                bead = label(h[j + 5]);
                placed = 0;
            }
            const label facei = locator_.faceFrom(proci, label(h[j]));
            if (facei < 0)
            {
                continue;
            }
            const point p(h[j + 1], h[j + 2], h[j + 3]);
            const label seed = mesh_.faceOwner()[facei];
            label exitFace = -1;
            label c = locator_.walk(Cf[facei], seed, p, exitFace);
            if (c < 0 && exitFace < 0)
            {
                c = locator_.findNear(p, seed);
            }
            if (c >= 0)
            {
                solid[c] += h[j + 4];
                placed += h[j + 4];
            }
        }
        if (placed > 0)
        {
            replies[proci].append(scalar(bead));
            replies[proci].append(placed);
        }
    }
    return replies;
}


Foam::tmp<Foam::scalarField> Foam::voidfractionField::solidVolume
(
    const UList<point>& x,
    const UList<scalar>& r,
    const labelList& cells
) const
{
    tmp<scalarField> tsolid(new scalarField(mesh_.nCells(), Zero));
    scalarField& solid = tsolid.ref();

    // Volume that a model puts outside the mesh goes back to the centre cell;
    // in parallel the pieces beyond a processor face go to the rank across,
    // which adds them and says how much it placed
    const bool spills = model_->spillsFromCentreCell();
    const bool halos = spills && Pstream::parRun();
    // per rank: (face index there, x, y, z, volume, bead) of each piece
    List<DynamicList<scalar>> send(halos ? Pstream::nProcs() : 0);
    DynamicList<voidFractionModel::beyondPiece> beyond;
    DynamicList<label> waiting;
    scalarList added(halos ? x.size() : 0, scalar(0));
    forAll(x, k)
    {
        if (k + prefetchAhead < x.size())
        {
            const label ahead = cells[k + prefetchAhead];
            model_->prefetch(ahead);
            prefetchCell(solid, ahead);
        }
        beyond.clear();
        const scalar a = model_->add(x[k], r[k], cells[k], solid, beyond);
        if (beyond.empty())
        {
            if (spills)
            {
                solid[cells[k]] += sphereVolume(r[k]) - a;
            }
            continue;
        }
        added[k] = a;
        waiting.append(k);
        for (const auto& piece : beyond)
        {
            DynamicList<scalar>& out = send[piece.proci];
            out.append(scalar(piece.index));
            out.append(piece.position.x());
            out.append(piece.position.y());
            out.append(piece.position.z());
            out.append(piece.volume);
            out.append(scalar(k));
        }
    }
    if (!halos)
    {
        return tsolid;
    }
    // The pieces of other ranks' beads beyond their processor faces: each
    // is found by a walk from this side of the face it crossed
    const List<scalarList> theirs(exchangeRecords(send));
    const List<DynamicList<scalar>> replies(placeTheirPieces(theirs, solid));
    const List<scalarList> got(exchangeRecords(replies));
    forAll(got, proci)
    {
        if (proci == Pstream::myProcNo())
        {
            continue;
        }
        for (label j = 0; j + 2 <= got[proci].size(); j += 2)
        {
            added[label(got[proci][j])] += got[proci][j + 1];
        }
    }
    for (const label k : waiting)
    {
        solid[cells[k]] += sphereVolume(r[k]) - added[k];
    }
    return tsolid;
}


Foam::tmp<Foam::scalarField> Foam::voidfractionField::voidfractionOf
(
    const scalarField& solidVolume
) const
{
    scalarField limited(solidVolume);
    packing_.limit(limited);
    return voidfractionOfCapped(limited);
}


Foam::tmp<Foam::scalarField> Foam::voidfractionField::voidfractionOfCapped
(
    const scalarField& limited
) const
{
    volScalarField solid
    (
        IOobject("solidFraction", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimless, Zero),
        exchangeTypes(mesh_)
    );
    solid.primitiveFieldRef() = limited/mesh_.V();
    solid.correctBoundaryConditions();
    smoother_.smooth(solid);
    return max(1 - solid.primitiveField(), voidfractionMin_);
}


void Foam::voidfractionField::update
(
    const demExchange& beads,
    const labelList& cells,
    const bool shiftOld
)
{
    // The beads held here, and which of them are new since the last step
    DynamicList<point> x;
    DynamicList<scalar> r;
    DynamicList<label> c;
    DynamicList<label> tags;
    DynamicList<label> fresh;
    forAll(cells, k)
    {
        if (cells[k] >= 0 && beads.finitePosition(k))
        {
            if (beads.tag(k) > lastMaxTag_)
            {
                fresh.append(x.size());
            }
            x.append(beads.x(k));
            r.append(beads.radius(k));
            c.append(cells[k]);
            tags.append(beads.tag(k));
        }
    }
    // ... and those in LIGGGHTS (this rank's own atoms), held or not
    label nPresent = 0;
    label nNew = 0;
    label maxTag = lastMaxTag_;
    for (label k = 0; k < beads.nOwn(); ++k)
    {
        if (beads.finitePosition(k))
        {
            ++nPresent;
            nNew += beads.tag(k) > lastMaxTag_ ? 1 : 0;
            maxTag = max(maxTag, beads.tag(k));
        }
    }
    reduce(nPresent, sumOp<label>());
    reduce(nNew, sumOp<label>());
    reduce(maxTag, maxOp<label>());

    const scalarField solidAll(solidVolume(x, r, c));
    // Cells smaller than a bead pass what they cannot hold to their
    // neighbours (voidfractionOf does the same on every field it is given);
    // the raw figure (what the stability check judges) is taken after that,
    // before smoothing and the lower bound
    scalarField solidHeld(solidAll);
    packing_.limit(solidHeld);
    if (packing_.lastSweeps() > 0)
    {
        Info<< "    packing limit: " << packing_.lastMoved() << " m^3 passed on in "
            << packing_.lastSweeps() << " sweeps" << endl;
    }

    const scalarField& V = mesh_.V();
    rawMin_ = 1;
    rawMinCell_ = -1;
    forAll(solidHeld, celli)
    {
        if (1 - solidHeld[celli]/V[celli] < rawMin_)
        {
            rawMin_ = 1 - solidHeld[celli]/V[celli];
            rawMinCell_ = celli;
        }
    }
    reduce(rawMin_, minOp<scalar>());

    voidfraction_.primitiveFieldRef() = voidfractionOfCapped(solidHeld);
    voidfraction_.correctBoundaryConditions();
    min_ = gMin(voidfraction_.primitiveField());

    nInserted_ = nNew;
    nRemoved_ = nPresentPrev_ < 0 ? 0 : max(label(0), nPresentPrev_ + nNew - nPresent);
    if (shiftOld && (nInserted_ > 0 || nRemoved_ > 0))
    {
        // d(eps)/dt without them: the old eps gets the new beads' share of
        // this step's eps and loses the removed ones' share of last step's
        // (taken against this step's other beads, the nearest available)
        scalarField shift(mesh_.nCells(), Zero);
        if (nInserted_ > 0)
        {
            const scalarField solidNew
            (
                solidVolume
                (
                    UIndirectList<point>(x, fresh)(),
                    UIndirectList<scalar>(r, fresh)(),
                    labelList(UIndirectList<label>(c, fresh))
                )
            );
            shift += voidfraction_.primitiveField() - voidfractionOf(solidAll - solidNew);
        }
        if (nRemoved_ > 0)
        {
            // Rare (an outlet, a deleting region): every rank learns which
            // tags are still in, and spreads its own last-step beads that are not
            List<labelList> inNow(Pstream::nProcs());
            {
                DynamicList<label> mine(beads.nOwn());
                for (label k = 0; k < beads.nOwn(); ++k)
                {
                    if (beads.finitePosition(k))
                    {
                        mine.append(beads.tag(k));
                    }
                }
                inNow[Pstream::myProcNo()].transfer(mine);
            }
            Pstream::gatherList(inNow);
            Pstream::scatterList(inNow);
            labelHashSet in;
            for (const labelList& t : inNow)
            {
                in.insert(t);
            }
            DynamicList<label> gone;
            forAll(tagsPrev_, j)
            {
                if (!in.found(tagsPrev_[j]))
                {
                    gone.append(j);
                }
            }
            const scalarField solidGone
            (
                solidVolume
                (
                    UIndirectList<point>(xPrev_, gone)(),
                    UIndirectList<scalar>(rPrev_, gone)(),
                    labelList(UIndirectList<label>(cellsPrev_, gone))
                )
            );
            shift +=
                voidfraction_.primitiveField() - voidfractionOf(solidAll + solidGone);
        }
        shiftOldTime(shift);
    }

    lastMaxTag_ = maxTag;
    nPresentPrev_ = nPresent;
    xPrev_.transfer(x);
    rPrev_.transfer(r);
    cellsPrev_.transfer(c);
    tagsPrev_.transfer(tags);
}


void Foam::voidfractionField::shiftOldTime(const scalarField& shift)
{
    const auto shifted = [&](volScalarField& eps)
    {
        eps.primitiveFieldRef() =
            min(max(eps.primitiveField() + shift, voidfractionMin_), scalar(1));
        eps.correctBoundaryConditions();
    };
    shifted(voidfraction_.oldTime());
    if (voidfraction_.nOldTimes() > 1)
    {
        // Second-order time schemes read eps two steps back as well
        shifted(voidfraction_.oldTime().oldTime());
    }
}


void Foam::voidfractionField::presentAtCheckpoint
(
    const demExchange& beads,
    const label maxTag
)
{
    label n = 0;
    for (label k = 0; k < beads.nOwn(); ++k)
    {
        n += beads.finitePosition(k) && beads.tag(k) <= maxTag ? 1 : 0;
    }
    lastMaxTag_ = maxTag;
    nPresentPrev_ = returnReduce(n, sumOp<label>());
    xPrev_.clear();
    rPrev_.clear();
    cellsPrev_.clear();
    tagsPrev_.clear();
}


void Foam::voidfractionField::startFromCurrent()
{
    voidfraction_.oldTime() == voidfraction_;
}
