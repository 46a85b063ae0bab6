/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "demCoupling.H"

#include <chrono>

namespace
{

using clock_type = std::chrono::steady_clock;

double secondsSince(const clock_type::time_point& t0)
{
    return std::chrono::duration<double>(clock_type::now() - t0).count();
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

//- The coupling interval as a whole number of DEM steps
Foam::label demStepsOf(const Foam::dictionary& dict, const Foam::Time& runTime)
{
    using namespace Foam;
    const scalar dtDem = dict.get<scalar>("demTimeStep");
    const scalar dtCfd = runTime.deltaTValue();
    const scalar ratio = dtCfd/dtDem;
    const label n = label(std::round(ratio));
    if (n < 1 || mag(ratio - n) > 1e-6*ratio)
    {
        FatalIOErrorInFunction(dict)
            << "deltaT/demTimeStep = " << dtCfd << "/" << dtDem << " = "
            << ratio << " is not a whole number" << exit(FatalIOError);
    }
    return n;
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
    const MRFZoneList& MRF,
    const vector& g,
    const scalar rhoF,
    const scalar muF
)
:
    mesh_(U.mesh()),
    form_(vansFormNames().getOrDefault("modelType", dict, vansForm::A)),
    rhoF_(rhoF),
    demSteps_(demStepsOf(dict, U.mesh().time())),
    initialisedMPI_(false),
    demComm_(MPI_COMM_NULL),
    dem_(),
    locator_(mesh_),
    cells_(locator_),
    smoother_
    (
        mesh_, dict, dict.getOrDefault<scalar>("referenceDiameter", 0)
    ),
    voidfraction_(dict, locator_, smoother_, voidfraction),
    momentum_(dict, form_, smoother_, U, phi, p, voidfraction, MRF, g, rhoF, muF),
    beads_(),
    insertion_(),
    firstStep_(true),
    resumed_
    (
        voidfraction.readOpt() == IOobject::MUST_READ
     && mesh_.time().startTime().value() > 0
    ),
    checkpointMaxTag_(0),
    times_()
{
    startDem(dict);
    beads_.reset
    (
        new demExchange
        (
            *dem_,
            momentum_.needsOmega(),
            momentum_.implicitParticles(),
            momentum_.spinCoupling(),
            momentum_.needsAcceleration()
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

    const scalar dtDem = dict.get<scalar>("demTimeStep");
    const scalar dtScript = dem_->timestep();
    if (mag(dtScript - dtDem) > 1e-9*dtDem)
    {
        FatalIOErrorInFunction(dict)
            << "demTimeStep " << dtDem << " differs from the LIGGGHTS script's"
            << " timestep " << dtScript << exit(FatalIOError);
    }
    Info<< "Coupling every " << demSteps_ << " DEM steps, model "
        << vansFormNames()[form_]
        << (momentum_.implicitParticles() ? ", implicit particle drag" : "")
        << endl;

    log_.reset(new couplingLog(mesh_.time()));
}


Foam::demCoupling::~demCoupling()
{
    beads_.clear();
    dem_.clear();
    MPI_Comm_free(&demComm_);
    if (initialisedMPI_)
    {
        MPI_Finalize();
    }
}


// * * * * * * * * * * * * * * * Private Functions  * * * * * * * * * * * * //

void Foam::demCoupling::startDem(const dictionary& dict)
{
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
    beads_->pull();
    times_.exchange = secondsSince(t0);

    t0 = clock_type::now();
    cells_.locate(*beads_);
    times_.locate = secondsSince(t0);

    t0 = clock_type::now();
    if (startStep && resumed_)
    {
        // The checkpoint's beads were there at the old time: those LIGGGHTS
        // holds now with a tag it had then; any newer one was inserted
        voidfraction_.presentAtCheckpoint(*beads_, checkpointMaxTag_);
    }
    // A fresh start's beads were not inserted during its first step
    voidfraction_.update(*beads_, cells_.cells(), !startStep || resumed_);
    if (startStep && !resumed_)
    {
        // Beads present at the start were not "inserted" during the step:
        // no d(eps)/dt from the initial eps = 1
        voidfraction_.startFromCurrent();
    }
    times_.voidfraction = secondsSince(t0);

    t0 = clock_type::now();
    momentum_.compute(*beads_, cells_.cells(), voidfraction_.field());
    times_.forces = secondsSince(t0);

    t0 = clock_type::now();
    beads_->push(cells_.cells());
    times_.exchange += secondsSince(t0);
}


void Foam::demCoupling::writeLog(const scalar courant, const scalar fluidSeconds) const
{
    couplingRow row;
    row.nParticles = cells_.nParticles();
    row.nLost = cells_.nLost();
    row.nNonFinite = cells_.nNonFinite();
    row.minVoidfractionRaw = voidfraction_.rawMin();
    row.minVoidfraction = voidfraction_.fluidMin();
    row.sumForce = momentum_.sumForce();
    row.courant = courant;
    row.times = times_;
    row.tFluid = fluidSeconds;
    row.sumReacting = momentum_.sumReacting();
    row.sumFluidSource = momentum_.sumFluidSource();
    row.sumFluidSolved = momentum_.sumFluidSolved();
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
    momentum_.writeState(file.path());
}
