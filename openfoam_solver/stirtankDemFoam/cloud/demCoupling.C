/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "demCoupling.H"
#include "Pstream.H"
#include "couplingTools.H"

#include <chrono>
#include <cstring>

namespace
{

using clock_type = std::chrono::steady_clock;

double secondsSince(const clock_type::time_point& t0)
{
    return std::chrono::duration<double>(clock_type::now() - t0).count();
}

bool finiteVec(const double* a)
{
    return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

//- Start MPI for a serial OpenFOAM run (LIGGGHTS always needs it)
bool ensureMPI()
{
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised)
    {
        MPI_Init(nullptr, nullptr);
        return true;
    }
    return false;
}

} // namespace


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * //

Foam::demCoupling::demCoupling
(
    const IOdictionary& dict,
    const volVectorField& U,
    const surfaceScalarField& phi,
    const volScalarField& p,
    volScalarField& voidfraction,
    const vector& g,
    const scalar rhoF,
    const scalar muF
)
:
    mesh_(U.mesh()),
    dict_(dict),
    form_(vansFormNames().getOrDefault("modelType", dict, vansForm::A)),
    implicitParticles_(dict.getOrDefault<bool>("implicitParticleDrag", false)),
    fluxVelocity_
    (
        dict.getOrDefault<word>("dragVelocity", "cell") == "flux"
    ),
    rhoF_(rhoF),
    muF_(muF),
    voidfractionMin_(dict.getOrDefault<scalar>("voidfractionMin", 0.3)),
    demSteps_(0),
    dem_(),
    locator_(mesh_),
    fields_(U, phi, p, voidfraction, g, rhoF, muF),
    drag_(dragModel::New(dict)),
    voidFraction_(voidFractionModel::New(dict, locator_)),
    forces_(),
    reacts_(),
    needsOmega_(false),
    spinCoupling_(dict.getOrDefault<bool>("spinCoupling", false)),
    needsAcceleration_(false),
    forceLog_(dict.getOrDefault<label>("forceLog", 0)),
    initialisedMPI_(false),
    demComm_(MPI_COMM_NULL),
    smoother_(),
    packing_(),
    voidfraction_(voidfraction),
    Ksl_
    (
        IOobject("Ksl", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimless/dimTime, Zero),
        exchangeTypes(U.mesh())
    ),
    KslUs_
    (
        IOobject("KslUs", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedVector(dimAcceleration, Zero),
        exchangeTypes(U.mesh())
    ),
    fReaction_
    (
        IOobject("fReaction", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedVector(dimAcceleration, Zero),
        exchangeTypes(U.mesh())
    ),
    nAlloc_(-1),
    x_(nullptr),
    v_(nullptr),
    r_(nullptr),
    omega_(nullptr),
    fPush_(nullptr),
    KPush_(nullptr),
    ufPush_(nullptr),
    torquePush_(nullptr),
    vPrev_(),
    vPrevValid_(),
    cells_(),
    present_(),
    xPrev_(),
    rPrev_(),
    cellsPrev_(),
    nInserted_(0),
    nRemoved_(0),
    nParticles_(0),
    nLost_(0),
    nNonFinite_(0),
    rawMinVoidfraction_(1),
    rawMinCell_(-1),
    minVoidfraction_(1),
    firstStep_(true),
    resumed_
    (
        voidfraction.readOpt() == IOobject::MUST_READ
     && mesh_.time().startTime().value() > 0
    ),
    checkpointMaxTag_(0),
    sumForce_(Zero),
    sumReacting_(Zero),
    sumFluidSource_(Zero),
    times_()
{
    const word dragVelocity(dict.getOrDefault<word>("dragVelocity", "cell"));
    if (dragVelocity != "flux" && dragVelocity != "cell")
    {
        FatalIOErrorInFunction(dict)
            << "dragVelocity " << dragVelocity << " is not flux or cell"
            << exit(FatalIOError);
    }
    if (voidfractionMin_ <= 0 || voidfractionMin_ >= 1)
    {
        FatalIOErrorInFunction(dict)
            << "voidfractionMin " << voidfractionMin_ << " outside (0, 1)"
            << exit(FatalIOError);
    }

    // Time steps: the coupling interval is the fluid step, an integer
    // number of DEM steps
    const scalar dtDem = dict.get<scalar>("demTimeStep");
    const scalar dtCfd = mesh_.time().deltaTValue();
    const scalar ratio = dtCfd/dtDem;
    demSteps_ = label(std::round(ratio));
    if (demSteps_ < 1 || mag(ratio - demSteps_) > 1e-6*ratio)
    {
        FatalIOErrorInFunction(dict)
            << "deltaT/demTimeStep = " << dtCfd << "/" << dtDem << " = "
            << ratio << " is not a whole number" << exit(FatalIOError);
    }

    // Extra forces, exactly those named
    const wordList names(dict.getOrDefault<wordList>("forceModels", wordList()));
    if (names.found("buoyancy") && names.found("pressureGradient"))
    {
        FatalIOErrorInFunction(dict)
            << "forceModels lists buoyancy and pressureGradient: the pressure"
            << " gradient force already holds the buoyancy; keep one"
            << exit(FatalIOError);
    }
    forces_.setSize(names.size());
    reacts_.setSize(names.size());
    forAll(names, i)
    {
        forces_.set(i, forceModel::New(names[i], dict, fields_));
        reacts_[i] = forces_[i].reactsOnFluid(form_);
        needsOmega_ = needsOmega_ || forces_[i].needsOmega();
        needsAcceleration_ =
            needsAcceleration_ || forces_[i].needsParticleAcceleration();
        if (forces_[i].needsOmega() && !spinCoupling_)
        {
            FatalIOErrorInFunction(dict)
                << "force model " << names[i] << " reads the particle spin, but"
                << " spinCoupling is off, so LIGGGHTS does not transfer omega;"
                << " set spinCoupling true (and transfer_torque yes in the"
                << " couple/cfd/force fix)" << exit(FatalIOError);
        }
    }
    needsOmega_ = needsOmega_ || spinCoupling_;
    if (spinCoupling_ && implicitParticles_)
    {
        FatalIOErrorInFunction(dict)
            << "spinCoupling with implicitParticleDrag: LIGGGHTS 3.8's"
            << " couple/cfd/force/implicit does not apply the pushed torque"
            << " (hdtorque); use the explicit particle drag for spin coupling"
            << exit(FatalIOError);
    }
    if (forceLog_ < 0)
    {
        FatalIOErrorInFunction(dict)
            << "forceLog " << forceLog_ << " < 0: the number of atom ids to log"
            << exit(FatalIOError);
    }

    smoother_.reset
    (
        new fieldSmoother
        (
            mesh_, dict, dict.getOrDefault<scalar>("referenceDiameter", 0)
        )
    );
    if
    (
        dict.subOrEmptyDict("smoothing").getOrDefault<scalar>("length", 0) > 0
     && dict.getOrDefault<scalar>("referenceDiameter", 0) <= 0
    )
    {
        FatalIOErrorInFunction(dict)
            << "smoothing needs referenceDiameter > 0 [m]" << exit(FatalIOError);
    }

    // By default a cell holds at most what the fluid's lower bound lets it:
    // only volume that the bound would otherwise throw away is moved
    packing_.reset
    (
        new packingLimiter
        (
            mesh_, dict.getOrDefault<scalar>("packingLimit", 1 - voidfractionMin_)
        )
    );

    // LIGGGHTS in the same MPI job
    // LIGGGHTS gets its own communicator so its messages never meet OpenFOAM's
    initialisedMPI_ = ensureMPI();
    MPI_Comm_dup(MPI_COMM_WORLD, &demComm_);
    const fileName script(dict.get<fileName>("liggghtsScript"));
    if (!isFile(script))
    {
        FatalIOErrorInFunction(dict)
            << "liggghtsScript " << script << " not found (relative to "
            << cwd() << ")" << exit(FatalIOError);
    }
    Info<< "Starting LIGGGHTS with " << script << endl;
    dem_.reset
    (
        new stirtank::LiggghtsBridge
        (
            demComm_,
            script,
            dict.getOrDefault<fileName>("liggghtsLog", "log.liggghts")
        )
    );
    insertion_.reset
    (
        new insertionSchedule(dict.subOrEmptyDict("insertion"), dem_->step())
    );
    if (resumed_)
    {
        checkpointMaxTag_ = dem_->maxTag();
        Info<< "Resumed at DEM step " << dem_->step() << " with "
            << label(dem_->nParticles()) << " beads; the first step's old void"
            << " fraction is the checkpoint's" << endl;
    }

    // Pulling before any run crashes LIGGGHTS: one set-up step now, and the
    // first coupling step runs one step less to stay in time with the fluid
    runDem(1);

    const scalar dtScript = dem_->timestep();
    if (mag(dtScript - dtDem) > 1e-9*dtDem)
    {
        FatalIOErrorInFunction(dict)
            << "demTimeStep " << dtDem << " differs from the LIGGGHTS script's"
            << " timestep " << dtScript << exit(FatalIOError);
    }
    Info<< "Coupling every " << demSteps_ << " DEM steps, model " << vansFormNames()[form_]
        << (implicitParticles_ ? ", implicit particle drag" : "") << endl;

    log_.reset(new couplingLog(mesh_.time()));
    if (forceLog_ > 0)
    {
        forceLogFile_.reset(new particleForceLog(mesh_.time(), names));
    }
}


Foam::demCoupling::~demCoupling()
{
    for (double** a : {x_, v_, r_, omega_, fPush_, KPush_, ufPush_, torquePush_})
    {
        double** b = a;
        stirtank::LiggghtsBridge::release(b);
    }
    dem_.clear();
    MPI_Comm_free(&demComm_);
    if (initialisedMPI_)
    {
        MPI_Finalize();
    }
}


// * * * * * * * * * * * * * * * Private Functions  * * * * * * * * * * * * //

void Foam::demCoupling::allocate(const int maxTag)
{
    if (maxTag == nAlloc_)
    {
        return;
    }
    dem_->allocate(x_, 3, 0);
    dem_->allocate(v_, 3, 0);
    dem_->allocate(r_, 1, 0);
    dem_->allocate(fPush_, 3, 0);
    if (needsOmega_)
    {
        dem_->allocate(omega_, 3, 0);
    }
    if (implicitParticles_)
    {
        dem_->allocate(KPush_, 1, 0);
        dem_->allocate(ufPush_, 3, 0);
    }
    if (spinCoupling_)
    {
        dem_->allocate(torquePush_, 3, 0);
    }
    if (needsAcceleration_)
    {
        vPrev_.setSize(maxTag, Zero);
        vPrevValid_.setSize(maxTag, false);
    }
    const label old = cells_.size();
    cells_.setSize(maxTag);
    for (label i = old; i < maxTag; ++i)
    {
        cells_[i] = -1;
    }
    nAlloc_ = maxTag;
}


Foam::labelList Foam::demCoupling::heldAnywhere(const int maxTag) const
{
    // How many ranks hold each particle in one of their cells (0: none)
    labelList held(maxTag, Zero);
    for (int i = 0; i < maxTag; ++i)
    {
        held[i] = cells_[i] >= 0 ? 1 : 0;
    }
    Pstream::listCombineGather(held, plusEqOp<label>());
    Pstream::listCombineScatter(held);
    return held;
}


void Foam::demCoupling::locate(const int maxTag)
{
    label found = 0;
    nParticles_ = 0;
    nNonFinite_ = 0;
    for (int i = 0; i < maxTag; ++i)
    {
        if (r_[i][0] <= 0)
        {
            cells_[i] = -1;
            continue;
        }
        ++nParticles_;
        if (!finiteVec(x_[i]) || !finiteVec(v_[i]))
        {
            ++nNonFinite_;
            cells_[i] = -1;
            continue;
        }
        // A particle moves a small part of a cell per coupling step: its last
        // cell, or one next to it, holds it
        const point p(x_[i][0], x_[i][1], x_[i][2]);
        const label last = cells_[i];
        cells_[i] = locator_.findNear(p, last);
        // findNear gives up on a point beyond a wall face of the last cell: a
        // bead at a blade tip (2.5 m/s, a blade cell per step) can be past the
        // thin blade in a fluid cell on its other side, so search in full
        if (cells_[i] < 0 && last >= 0)
        {
            cells_[i] = locator_.find(p, last);
        }
        if (cells_[i] >= 0)
        {
            ++found;
        }
    }
    reduce(found, sumOp<label>());
    nLost_ = max(label(0), nParticles_ - nNonFinite_ - found);
    if (nLost_ == 0)
    {
        return;
    }

    // Some particle is in no rank's cells: if it is within its radius of a
    // wall (pressed into it, or between faceted walls) it belongs to the wall
    // cell; only particles no rank found are tried, so none is counted twice
    const labelList foundAnywhere(heldAnywhere(maxTag));
    label snapped = 0;
    for (int i = 0; i < maxTag; ++i)
    {
        if (foundAnywhere[i] || r_[i][0] <= 0 || !finiteVec(x_[i]) || !finiteVec(v_[i]))
        {
            continue;
        }
        const point x(x_[i][0], x_[i][1], x_[i][2]);
        cells_[i] = locator_.findNearWall(x, r_[i][0]);
        if (cells_[i] >= 0)
        {
            ++snapped;
        }
    }
    reduce(snapped, sumOp<label>());
    nLost_ = max(label(0), nLost_ - snapped);

    // Name the lost ones, for the diagnosis (every rank knows the positions)
    if (nLost_ > 0)
    {
        const labelList claimed(heldAnywhere(maxTag));
        label named = 0;
        for (int i = 0; i < maxTag && named < 5; ++i)
        {
            if (!claimed[i] && r_[i][0] > 0 && finiteVec(x_[i]))
            {
                Info<< "    lost particle tag " << i + 1 << " at ("
                    << x_[i][0] << ' ' << x_[i][1] << ' ' << x_[i][2]
                    << "), velocity (" << v_[i][0] << ' ' << v_[i][1] << ' '
                    << v_[i][2] << ")" << endl;
                ++named;
            }
        }
    }
}


Foam::tmp<Foam::scalarField> Foam::demCoupling::solidVolume
(
    const boolList& use,
    const UList<point>& x,
    const UList<scalar>& r,
    const labelList& cells
) const
{
    // Solid volume per cell of the particles picked by use
    const label n = use.size();
    tmp<scalarField> tsolid(new scalarField(mesh_.nCells(), Zero));
    scalarField& solid = tsolid.ref();

    // Volume that a model puts outside the mesh goes back to the centre cell;
    // in parallel the pieces may sit on other ranks, so sum them first
    const bool spills = voidFraction_->spillsFromCentreCell();
    scalarList added(spills && Pstream::parRun() ? n : 0, scalar(0));

    for (label i = 0; i < n; ++i)
    {
        if (!use[i])
        {
            continue;
        }
        const scalar a = voidFraction_->add(x[i], r[i], cells[i], solid);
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


Foam::tmp<Foam::scalarField> Foam::demCoupling::voidfractionOf
(
    const scalarField& solidVolume
) const
{
    // Capped per cell, smoothed and bounded, exactly as the fluid sees it
    scalarField limited(solidVolume);
    packing_->limit(limited);
    volScalarField solid
    (
        IOobject("solidFraction", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimless, Zero),
        exchangeTypes(mesh_)
    );
    solid.primitiveFieldRef() = limited/mesh_.V();
    solid.correctBoundaryConditions();
    smoother_->smooth(solid);
    return max(1 - solid.primitiveField(), voidfractionMin_);
}


void Foam::demCoupling::computeVoidfraction(const int maxTag, const bool shiftOldTime)
{
    List<point> x(maxTag);
    scalarList r(maxTag);
    boolList here(maxTag, false);
    for (int i = 0; i < maxTag; ++i)
    {
        x[i] = point(x_[i][0], x_[i][1], x_[i][2]);
        r[i] = r_[i][0];
        here[i] = r_[i][0] > 0 && finiteVec(x_[i]);
    }
    const scalarField solidAll(solidVolume(here, x, r, cells_));
    // Cells smaller than a bead pass what they cannot hold to their
    // neighbours (voidfractionOf does the same on every field it is given);
    // the raw figure (what the stability check judges) is taken after that,
    // before smoothing and the lower bound
    scalarField solidHeld(solidAll);
    packing_->limit(solidHeld);
    if (packing_->lastSweeps() > 0)
    {
        Info<< "    packing limit: " << packing_->lastMoved() << " m^3 passed on in "
            << packing_->lastSweeps() << " sweeps" << endl;
    }

    const scalarField& V = mesh_.V();
    rawMinVoidfraction_ = 1;
    rawMinCell_ = -1;
    forAll(solidHeld, celli)
    {
        if (1 - solidHeld[celli]/V[celli] < rawMinVoidfraction_)
        {
            rawMinVoidfraction_ = 1 - solidHeld[celli]/V[celli];
            rawMinCell_ = celli;
        }
    }
    reduce(rawMinVoidfraction_, minOp<scalar>());

    voidfraction_.primitiveFieldRef() = voidfractionOf(solidAll);
    voidfraction_.correctBoundaryConditions();
    minVoidfraction_ = gMin(voidfraction_.primitiveField());

    // Particles new this step (tag absent last step) and those gone since
    const label nPrev = present_.size();
    boolList isNew(maxTag, false);
    boolList isGone(nPrev, false);
    nInserted_ = 0;
    nRemoved_ = 0;
    for (label i = 0; i < max(label(maxTag), nPrev); ++i)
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
    if (shiftOldTime && (nInserted_ > 0 || nRemoved_ > 0))
    {
        // d(eps)/dt without them: the old eps gets the new particles' share
        // of this step's eps and loses the removed ones' share of last step's
        // (taken against this step's other particles, the nearest available)
        scalarField shift(mesh_.nCells(), Zero);
        if (nInserted_ > 0)
        {
            shift +=
                voidfraction_.primitiveField()
              - voidfractionOf(solidAll - solidVolume(isNew, x, r, cells_));
        }
        if (nRemoved_ > 0)
        {
            const scalarField solidGone(solidVolume(isGone, xPrev_, rPrev_, cellsPrev_));
            shift += voidfraction_.primitiveField() - voidfractionOf(solidAll + solidGone);
        }
        volScalarField& eps0 = voidfraction_.oldTime();
        eps0.primitiveFieldRef() =
            min(max(eps0.primitiveField() + shift, voidfractionMin_), scalar(1));
        eps0.correctBoundaryConditions();
        if (voidfraction_.nOldTimes() > 1)
        {
            // Second-order time schemes read eps two steps back as well
            volScalarField& eps00 = eps0.oldTime();
            eps00.primitiveFieldRef() =
                min(max(eps00.primitiveField() + shift, voidfractionMin_), scalar(1));
            eps00.correctBoundaryConditions();
        }
    }

    present_ = here;
    xPrev_ = x;
    rPrev_ = r;
    cellsPrev_ = cells_;
    cellsPrev_.setSize(maxTag);
}


void Foam::demCoupling::computeForces(const int maxTag)
{
    const scalarField& V = mesh_.V();
    fields_.clearCache();
    // The fluid velocity the particles see: rebuilt from the face fluxes, so
    // it carries exactly the volume that continuity moved (cell-centred U can
    // hold odd-even modes that the fluxes do not see)
    const volVectorField& U = fluxVelocity_ ? fields_.Uflux() : fields_.U();
    forAll(forces_, fi)
    {
        forces_[fi].prepare();
    }
    if (spinCoupling_ || forceLog_ > 0)
    {
        fields_.vorticity();
    }
    if (forceLog_ > 0)
    {
        fields_.laplacianU();
    }
    const scalar dt = mesh_.time().deltaTValue();

    // The particles this rank holds, as the models see them
    DynamicList<particleSample> held;
    for (int i = 0; i < maxTag; ++i)
    {
        const label celli = cells_[i];
        if (celli < 0)
        {
            continue;
        }
        particleSample s;
        s.index = i;
        s.cell = celli;
        s.x = point(x_[i][0], x_[i][1], x_[i][2]);
        s.v = vector(v_[i][0], v_[i][1], v_[i][2]);
        s.omega = Zero;
        if (needsOmega_)
        {
            s.omega = vector(omega_[i][0], omega_[i][1], omega_[i][2]);
        }
        s.dvdt = Zero;
        if (needsAcceleration_ && vPrevValid_[i])
        {
            s.dvdt = (s.v - vPrev_[i])/dt;
        }
        s.d = 2*r_[i][0];
        s.eps = voidfraction_[celli];
        s.Uf = U[celli];
        held.append(s);
    }
    // Velocities for next step's dv/dt: every rank knows every particle
    if (needsAcceleration_)
    {
        for (int i = 0; i < maxTag; ++i)
        {
            vPrevValid_[i] = r_[i][0] > 0 && finiteVec(v_[i]);
            vPrev_[i] = vector(v_[i][0], v_[i][1], v_[i][2]);
        }
    }
    forAll(forces_, fi)
    {
        forces_[fi].update(held, maxTag);
    }

    if (maxTag > 0)  // no arrays without particles
    {
        std::memset(fPush_[0], 0, sizeof(double)*3*maxTag);
        if (implicitParticles_)
        {
            std::memset(KPush_[0], 0, sizeof(double)*maxTag);
            std::memset(ufPush_[0], 0, sizeof(double)*3*maxTag);
        }
        if (spinCoupling_)
        {
            std::memset(torquePush_[0], 0, sizeof(double)*3*maxTag);
        }
    }

    scalarField& Ksl = Ksl_.primitiveFieldRef();
    vectorField& KslUs = KslUs_.primitiveFieldRef();
    vectorField& fReaction = fReaction_.primitiveFieldRef();
    Ksl = 0;
    KslUs = Zero;
    fReaction = Zero;
    sumForce_ = Zero;
    sumReacting_ = Zero;

    for (const particleSample& s : held)
    {
        const label i = s.index;
        const label celli = s.cell;
        const vector Ur = s.Uf - s.v;
        const scalar K = drag_->K(s.eps, mag(Ur), s.d, rhoF_, muF_);

        vector Su(Zero);
        vector SuReaction(Zero);
        forAll(forces_, fi)
        {
            const vector f = forces_[fi].force(s);
            Su += f;
            if (reacts_[fi])
            {
                SuReaction += f;
            }
        }

        const vector fParticle = K*Ur + Su;
        sumForce_ += fParticle;
        sumReacting_ += K*Ur + SuReaction;
        const vector fPushed = implicitParticles_ ? Su : fParticle;
        for (direction d = 0; d < 3; ++d)
        {
            fPush_[i][d] = fPushed[d];
        }
        if (implicitParticles_)
        {
            KPush_[i][0] = K;
            for (direction d = 0; d < 3; ++d)
            {
                ufPush_[i][d] = s.Uf[d];
            }
        }
        if (spinCoupling_)
        {
            const vector T =
                constant::mathematical::pi*muF_*pow3(s.d)
               *(0.5*fields_.vorticity()[celli] - s.omega);
            for (direction d = 0; d < 3; ++d)
            {
                torquePush_[i][d] = T[d];
            }
        }

        const scalar w = 1.0/(rhoF_*V[celli]);
        Ksl[celli] += w*K;
        KslUs[celli] += w*K*s.v;
        fReaction[celli] -= w*SuReaction;
    }
    reduce(sumForce_, sumOp<vector>());
    reduce(sumReacting_, sumOp<vector>());

    if (forceLog_ > 0)
    {
        logParticleForces(held);
    }

    Ksl_.correctBoundaryConditions();
    KslUs_.correctBoundaryConditions();
    fReaction_.correctBoundaryConditions();
    smoother_->smooth(Ksl_);
    smoother_->smooth(KslUs_);
    smoother_->smooth(fReaction_);

    // Deferred correction: the fluid takes -Ksl U implicitly (stable for dense
    // beds) plus Ksl (U - Uflux) at the current iterate, so once U settles it
    // feels exactly -Ksl (Uflux - Us): the particles' drag, with the velocity
    // they were given, and the cell-centred U's odd-even modes drop out
    if (fluxVelocity_)
    {
        KslUs_.primitiveFieldRef() +=
            Ksl_.primitiveField()*(fields_.U().primitiveField() - U.primitiveField());
        KslUs_.correctBoundaryConditions();
    }
    sumFluidSource();
}


void Foam::demCoupling::sumFluidSource()
{
    // What the fluid equation takes, -Ksl U + KslUs + fReaction (kinematic),
    // at the velocity U the particles saw, in newtons
    const vectorField& Uc = fields_.U().primitiveField();
    sumFluidSource_ = gSum
    (
        rhoF_*mesh_.V()
       *(
            KslUs_.primitiveField() + fReaction_.primitiveField()
          - Ksl_.primitiveField()*Uc
        )
    );
}


void Foam::demCoupling::logParticleForces(const UList<particleSample>& held)
{
    // Gather ids 1..N from the ranks holding them: 9 + nModels vectors each
    const label n = forceLog_;
    const label width = 9 + forces_.size();
    List<vector> rows(n*width, Zero);
    labelList seen(n, Zero);
    const volVectorField& curlU = fields_.vorticity();
    for (const particleSample& s : held)
    {
        if (s.index >= n)
        {
            continue;
        }
        vector* r = &rows[s.index*width];
        const vector Ur = s.Uf - s.v;
        r[0] = s.x;
        r[1] = s.Uf;
        r[2] = s.v;
        r[3] = s.omega;
        r[4] = curlU[s.cell];
        r[5] = s.dvdt;
        r[6] = fields_.laplacianU()[s.cell];
        r[7] = drag_->K(s.eps, mag(Ur), s.d, rhoF_, muF_)*Ur;
        forAll(forces_, fi)
        {
            r[8 + fi] = forces_[fi].force(s);
        }
        r[width - 1] =
            spinCoupling_
          ? constant::mathematical::pi*muF_*pow3(s.d)*(0.5*curlU[s.cell] - s.omega)
          : vector::zero;
        seen[s.index] = 1;
    }
    Pstream::listCombineGather(rows, plusEqOp<vector>());
    Pstream::listCombineGather(seen, plusEqOp<label>());
    forceLogFile_->write(mesh_.time().timeName(), rows, seen, width);
}


void Foam::demCoupling::runDem(const label n)
{
    const label before = label(dem_->nParticles());
    insertion_->defineDue(*dem_, label(dem_->step()), n);
    dem_->run(n);
    insertion_->dropDone(*dem_, before);
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::demCoupling::evolve()
{
    auto t0 = clock_type::now();
    const label n = firstStep_ ? demSteps_ - 1 : demSteps_;
    const bool startStep = firstStep_;
    firstStep_ = false;
    if (n > 0)
    {
        runDem(n);
    }
    times_.dem = secondsSince(t0);

    t0 = clock_type::now();
    const int maxTag = dem_->maxTag();
    allocate(maxTag);
    if (maxTag > 0)
    {
        dem_->pull("x", "vector-atom", x_);
        dem_->pull("v", "vector-atom", v_);
        dem_->pull("radius", "scalar-atom", r_);
        if (needsOmega_)
        {
            dem_->pull("omega", "vector-atom", omega_);
        }
    }
    times_.exchange = secondsSince(t0);

    t0 = clock_type::now();
    locate(maxTag);
    times_.locate = secondsSince(t0);

    t0 = clock_type::now();
    if (startStep && resumed_)
    {
        // The checkpoint's beads were there at the old time: those LIGGGHTS
        // holds now with a tag it had then; any newer one was inserted
        present_.setSize(min(label(maxTag), checkpointMaxTag_));
        forAll(present_, i)
        {
            present_[i] = r_[i][0] > 0 && finiteVec(x_[i]);
        }
    }
    // A fresh start's beads were not inserted during its first step
    computeVoidfraction(maxTag, !startStep || resumed_);
    if (startStep && !resumed_)
    {
        // Particles present at the start were not "inserted" during the step:
        // no d(eps)/dt from the initial eps = 1
        voidfraction_.oldTime() == voidfraction_;
    }
    times_.voidfraction = secondsSince(t0);

    t0 = clock_type::now();
    // also without particles: the exchange fields go to zero and the models
    // drop the state of particles that have left (Basset histories)
    computeForces(maxTag);
    times_.forces = secondsSince(t0);

    t0 = clock_type::now();
    if (maxTag > 0)
    {
        dem_->pushFluidForce
        (
            fPush_,
            implicitParticles_ ? KPush_ : nullptr,
            implicitParticles_ ? ufPush_ : nullptr
        );
        if (spinCoupling_)
        {
            dem_->push("hdtorque", "vector-atom", torquePush_);
        }
    }
    times_.exchange += secondsSince(t0);
}


void Foam::demCoupling::writeLog(const scalar courant, const scalar fluidSeconds) const
{
    couplingRow row;
    row.nParticles = nParticles_;
    row.nLost = nLost_;
    row.nNonFinite = nNonFinite_;
    row.minVoidfractionRaw = rawMinVoidfraction_;
    row.minVoidfraction = minVoidfraction_;
    row.sumForce = sumForce_;
    row.courant = courant;
    row.times = times_;
    row.tFluid = fluidSeconds;
    row.sumReacting = sumReacting_;
    row.sumFluidSource = sumFluidSource_;
    // The source the fluid took at the end of its solve (implicit Ksl U_new):
    // the difference to sumFluidSource is the implicit drag's lag, order K dU
    row.sumFluidSolved = gSum
    (
        rhoF_*mesh_.V()
       *(
            KslUs_.primitiveField() + fReaction_.primitiveField()
          - Ksl_.primitiveField()*fields_.U().primitiveField()
        )
    );
    log_->write(mesh_.time().timeName(), row);
}


void Foam::demCoupling::writeRestart(const fileName& file)
{
    mkDir(file.path());
    dem_->command("write_restart " + file);
    // write_restart re-initialises LIGGGHTS and moves atoms between ranks
    // without rebuilding the neighbour lists: the next run must set up again
    // (not in an emptied box: LIGGGHTS' set-up then fails on a zero sort bin)
    if (dem_->nParticles() > 0)
    {
        dem_->setUpNextRun();
    }
    forAll(forces_, fi)
    {
        forces_[fi].writeState(file.path(), mesh_.time().timeName());
    }
}
