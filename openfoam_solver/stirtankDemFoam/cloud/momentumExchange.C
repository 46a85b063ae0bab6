/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "momentumExchange.H"
#include "couplingTools.H"
#include "Pstream.H"

namespace
{

bool fluxVelocityOf(const Foam::dictionary& dict)
{
    using namespace Foam;
    const word dragVelocity(dict.getOrDefault<word>("dragVelocity", "cell"));
    if (dragVelocity != "flux" && dragVelocity != "cell")
    {
        FatalIOErrorInFunction(dict)
            << "dragVelocity " << dragVelocity << " is not flux or cell"
            << exit(FatalIOError);
    }
    return dragVelocity == "flux";
}

} // namespace


Foam::momentumExchange::momentumExchange
(
    const dictionary& dict,
    const vansForm form,
    const fieldSmoother& smoother,
    const volVectorField& U,
    const surfaceScalarField& phi,
    const volScalarField& p,
    const volScalarField& voidfraction,
    const MRFZoneList& MRF,
    const vector& g,
    const scalar rhoF,
    const scalar muF
)
:
    mesh_(U.mesh()),
    form_(form),
    rhoF_(rhoF),
    muF_(muF),
    implicitParticles_(dict.getOrDefault<bool>("implicitParticleDrag", false)),
    fluxVelocity_(fluxVelocityOf(dict)),
    spinCoupling_(dict.getOrDefault<bool>("spinCoupling", false)),
    forceLog_(dict.getOrDefault<label>("forceLog", 0)),
    smoother_(smoother),
    fields_(U, phi, p, voidfraction, MRF, g, rhoF, muF),
    drag_(dragModel::New(dict)),
    turbulentDrag_(turbulentDragCorrection::New(dict)),
    dissipation_(mesh_),
    epsilon_(nullptr),
    forces_(),
    reacts_(),
    addedMass_(),
    needsOmega_(false),
    needsAcceleration_(false),
    Ksl_
    (
        IOobject("Ksl", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimless/dimTime, Zero),
        exchangeTypes(mesh_)
    ),
    KslUs_
    (
        IOobject("KslUs", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedVector(dimAcceleration, Zero),
        exchangeTypes(mesh_)
    ),
    fReaction_
    (
        IOobject("fReaction", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedVector(dimAcceleration, Zero),
        exchangeTypes(mesh_)
    ),
    heldEntries_(),
    sumForce_(Zero),
    sumReacting_(Zero),
    sumFluidSource_(Zero)
{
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
    forAll(forces_, i)
    {
        if (forces_[i].implicitAddedMass() && !addedMass_)
        {
            if (fluxVelocity_)
            {
                FatalIOErrorInFunction(dict)
                    << "an implicit virtual mass with dragVelocity flux: the"
                    << " flux correction would act on its diagonal; use"
                    << " dragVelocity cell" << exit(FatalIOError);
            }
            // R reads the sample's dv/dt: the model must ask for it
            if (!forces_[i].needsParticleAcceleration())
            {
                FatalIOErrorInFunction(dict)
                    << "an implicit added mass needs the particle acceleration"
                    << exit(FatalIOError);
            }
            addedMass_.reset
            (
                new addedMassCoupling(dict, g, implicitParticles_)
            );
        }
    }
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
    if (forceLog_ > 0)
    {
        forceLogFile_.reset(new particleForceLog(mesh_.time(), names));
    }
}


Foam::DynamicList<Foam::particleSample> Foam::momentumExchange::heldSamples
(
    const demExchange& beads,
    const labelList& cells,
    const volScalarField& voidfraction,
    const volVectorField& U
)
{
    const scalar dt = mesh_.time().deltaTValue();
    DynamicList<particleSample> held;
    heldEntries_.clear();
    forAll(cells, k)
    {
        const label celli = cells[k];
        if (celli < 0)
        {
            continue;
        }
        const demExchange::bead& b = beads[k];
        particleSample s;
        s.index = b.tag - 1;
        s.cell = celli;
        s.x = b.x;
        s.v = b.v;
        s.omega = b.omega;
        s.dvdt = Zero;
        if (needsAcceleration_ && b.vPrevValid)
        {
            s.dvdt = (s.v - b.vPrev)/dt;
        }
        s.d = 2*b.r;
        s.eps = voidfraction[celli];
        s.Uf = U[celli];
        held.append(s);
        heldEntries_.append(k);
    }
    return held;
}


Foam::scalar Foam::momentumExchange::dragK(const particleSample& s) const
{
    const scalar K = drag_->K(s.eps, mag(s.Uf - s.v), s.d, rhoF_, muF_);
    if (!epsilon_)
    {
        return K;
    }
    return K*turbulentDrag_->factor(s.d, muF_/rhoF_, (*epsilon_)[s.cell]);
}


Foam::vector Foam::momentumExchange::spinTorque(const particleSample& s) const
{
    return
        constant::mathematical::pi*muF_*pow3(s.d)
       *(0.5*fields_.vorticity()[s.cell] - s.omega);
}


void Foam::momentumExchange::compute
(
    demExchange& beads,
    const labelList& cells,
    const volScalarField& voidfraction
)
{
    const label maxTag = beads.maxTag();
    const scalarField& V = mesh_.V();
    fields_.clearCache();
    // The fluid velocity the beads see: rebuilt from the face fluxes, so it
    // carries exactly the volume that continuity moved (cell-centred U can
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
    epsilon_ = turbulentDrag_ ? &dissipation_.field() : nullptr;
    const DynamicList<particleSample> held
    (
        heldSamples(beads, cells, voidfraction, U)
    );
    forAll(forces_, fi)
    {
        forces_[fi].update(held, maxTag);
    }
    if (addedMass_)
    {
        addedMass_->beginStep(maxTag);
    }
    const volVectorField* ddtU = addedMass_ ? &fields_.ddtU() : nullptr;
    const scalar dt = mesh_.time().deltaTValue();

    beads.clearPushed();
    scalarField& Ksl = Ksl_.primitiveFieldRef();
    vectorField& KslUs = KslUs_.primitiveFieldRef();
    vectorField& fReaction = fReaction_.primitiveFieldRef();
    Ksl = 0;
    KslUs = Zero;
    fReaction = Zero;
    sumForce_ = Zero;
    sumReacting_ = Zero;

    forAll(held, h)
    {
        const particleSample& s = held[h];
        const label i = heldEntries_[h];
        const label celli = s.cell;
        const vector Ur = s.Uf - s.v;
        scalar K = dragK(s);

        vector Su(Zero);
        vector SuReaction(Zero);
        scalar ma = 0;
        forAll(forces_, fi)
        {
            const vector f = forces_[fi].force(s);
            Su += f;
            if (reacts_[fi])
            {
                SuReaction += f;
            }
            if (addedMass_)
            {
                ma += forces_[fi].addedMass(s);
            }
        }
        // What the fluid takes explicitly, and the added mass on its diagonal
        vector fluidReaction = SuReaction;
        scalar Kam = 0;
        if (addedMass_)
        {
            const addedMassCoupling::split am = addedMass_->apply
            (
                s, K, Su, SuReaction, ma, (*ddtU)[celli], dt
            );
            K = am.K;
            Su = am.F;
            SuReaction = am.FReacting;
            fluidReaction = am.FReaction;
            Kam = am.Kfluid;
        }

        const vector fParticle = K*Ur + Su;
        sumForce_ += fParticle;
        sumReacting_ += K*Ur + SuReaction;
        beads.setForce(i, implicitParticles_ ? Su : fParticle);
        if (implicitParticles_)
        {
            beads.setImplicitDrag(i, K, s.Uf);
        }
        if (spinCoupling_)
        {
            beads.setTorque(i, spinTorque(s));
        }

        const scalar w = 1.0/(rhoF_*V[celli]);
        Ksl[celli] += w*K;
        KslUs[celli] += w*K*s.v;
        fReaction[celli] -= w*fluidReaction;
        if (addedMass_)
        {
            Ksl[celli] += w*Kam;
            KslUs[celli] += w*Kam*s.Uf;
        }
    }
    if (addedMass_)
    {
        addedMass_->endStep();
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
    smoother_.smooth(Ksl_);
    smoother_.smooth(KslUs_);
    smoother_.smooth(fReaction_);

    // Deferred correction: the fluid takes -Ksl U implicitly (stable for dense
    // beds) plus Ksl (U - Uflux) at the current iterate, so once U settles it
    // feels exactly -Ksl (Uflux - Us): the beads' drag, with the velocity
    // they were given, and the cell-centred U's odd-even modes drop out
    if (fluxVelocity_)
    {
        KslUs_.primitiveFieldRef() +=
            Ksl_.primitiveField()*(fields_.U().primitiveField() - U.primitiveField());
        KslUs_.correctBoundaryConditions();
    }
    sumFluidSource_ = fluidSource(fields_.U().primitiveField());
}


Foam::vector Foam::momentumExchange::fluidSource(const vectorField& U) const
{
    // What the fluid equation takes, -Ksl U + KslUs + fReaction (kinematic),
    // in newtons
    return gSum
    (
        rhoF_*mesh_.V()
       *(
            KslUs_.primitiveField() + fReaction_.primitiveField()
          - Ksl_.primitiveField()*U
        )
    );
}


Foam::vector Foam::momentumExchange::sumFluidSolved() const
{
    // The source the fluid took at the end of its solve (implicit Ksl U_new):
    // the difference to sumFluidSource is the implicit drag's lag, order K dU
    return fluidSource(fields_.U().primitiveField());
}


void Foam::momentumExchange::logParticleForces
(
    const UList<particleSample>& held
) const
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
        r[7] = dragK(s)*Ur;
        forAll(forces_, fi)
        {
            r[8 + fi] = forces_[fi].force(s);
        }
        r[width - 1] = spinCoupling_ ? spinTorque(s) : vector::zero;
        seen[s.index] = 1;
    }
    Pstream::listCombineGather(rows, plusEqOp<vector>());
    Pstream::listCombineGather(seen, plusEqOp<label>());
    forceLogFile_->write(mesh_.time().timeName(), rows, seen, width);
}


void Foam::momentumExchange::writeState(const fileName& dir) const
{
    forAll(forces_, fi)
    {
        forces_[fi].writeState(dir, mesh_.time().timeName());
    }
}
