/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "voidfractionField.H"
#include "couplingTools.H"
#include "Pstream.H"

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
    present_(),
    xPrev_(),
    rPrev_(),
    cellsPrev_(),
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


Foam::tmp<Foam::scalarField> Foam::voidfractionField::solidVolume
(
    const boolList& use,
    const UList<point>& x,
    const UList<scalar>& r,
    const labelList& cells
) const
{
    const label n = use.size();
    tmp<scalarField> tsolid(new scalarField(mesh_.nCells(), Zero));
    scalarField& solid = tsolid.ref();

    // Volume that a model puts outside the mesh goes back to the centre cell;
    // in parallel the pieces may sit on other ranks, so sum them first
    const bool spills = model_->spillsFromCentreCell();
    scalarList added(spills && Pstream::parRun() ? n : 0, scalar(0));

    for (label i = 0; i < n; ++i)
    {
        if (!use[i])
        {
            continue;
        }
        const scalar a = model_->add(x[i], r[i], cells[i], solid);
        if (added.size())
        {
            added[i] = a;
        }
        else if (spills && cells[i] >= 0)
        {
            solid[cells[i]] += sphereVolume(r[i]) - a;
        }
    }
    if (added.size())
    {
        Pstream::listCombineGather(added, plusEqOp<scalar>());
        Pstream::listCombineScatter(added);
        for (label i = 0; i < n; ++i)
        {
            if (use[i] && cells[i] >= 0)
            {
                solid[cells[i]] += sphereVolume(r[i]) - added[i];
            }
        }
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
    const label maxTag = beads.size();
    List<point> x(maxTag);
    scalarList r(maxTag);
    boolList here(maxTag, false);
    for (label i = 0; i < maxTag; ++i)
    {
        x[i] = beads.x(i);
        r[i] = beads.radius(i);
        here[i] = beads.present(i) && beads.finitePosition(i);
    }
    const scalarField solidAll(solidVolume(here, x, r, cells));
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

    voidfraction_.primitiveFieldRef() = voidfractionOf(solidAll);
    voidfraction_.correctBoundaryConditions();
    min_ = gMin(voidfraction_.primitiveField());

    // Beads new this step (tag absent last step) and those gone since
    const label nPrev = present_.size();
    boolList isNew(maxTag, false);
    boolList isGone(nPrev, false);
    nInserted_ = 0;
    nRemoved_ = 0;
    for (label i = 0; i < max(maxTag, nPrev); ++i)
    {
        const bool was = i < nPrev && present_[i];
        const bool is = i < maxTag && here[i];
        if (is && !was)
        {
            isNew[i] = true;
            ++nInserted_;
        }
        else if (was && !is)
        {
            isGone[i] = true;
            ++nRemoved_;
        }
    }
    if (shiftOld && (nInserted_ > 0 || nRemoved_ > 0))
    {
        // d(eps)/dt without them: the old eps gets the new beads' share of
        // this step's eps and loses the removed ones' share of last step's
        // (taken against this step's other beads, the nearest available)
        scalarField shift(mesh_.nCells(), Zero);
        if (nInserted_ > 0)
        {
            shift +=
                voidfraction_.primitiveField()
              - voidfractionOf(solidAll - solidVolume(isNew, x, r, cells));
        }
        if (nRemoved_ > 0)
        {
            const scalarField solidGone
            (
                solidVolume(isGone, xPrev_, rPrev_, cellsPrev_)
            );
            shift +=
                voidfraction_.primitiveField() - voidfractionOf(solidAll + solidGone);
        }
        shiftOldTime(shift);
    }

    present_ = here;
    xPrev_ = x;
    rPrev_ = r;
    cellsPrev_ = cells;
    cellsPrev_.setSize(maxTag);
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
    present_.setSize(min(beads.size(), maxTag));
    forAll(present_, i)
    {
        present_[i] = beads.present(i) && beads.finitePosition(i);
    }
}


void Foam::voidfractionField::startFromCurrent()
{
    voidfraction_.oldTime() == voidfraction_;
}
